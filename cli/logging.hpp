// --log-level and --quiet, for the commands that log while they work.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace deburr::cli {

void add_logging_options(CLI::App* cmd, std::string& level, bool& quiet);

// Logs to standard error from `level` on (warnings on with `quiet`);
// InputError for an unknown level.
void configure_logging(const std::string& level, bool quiet);

}  // namespace deburr::cli
