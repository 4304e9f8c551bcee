// Options several commands share, declared once so that their names,
// defaults and help read the same everywhere.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace deburr::cli {

inline constexpr const char* kDefaultDatabase = "deburr.db";

// --db FILE (default deburr.db).
inline void add_db_option(CLI::App* cmd, std::string& db,
                          const std::string& help = "Results database") {
  cmd->add_option("--db", db, help)->capture_default_str();
}

// --threads N: 0 for one per core.
inline void add_threads_option(CLI::App* cmd, int& threads) {
  cmd->add_option("--threads", threads, "Worker threads (0: one per core)")
      ->check(CLI::Range(0, 1024));
}

}  // namespace deburr::cli
