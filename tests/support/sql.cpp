#include "support/sql.hpp"

#include <chrono>
#include <filesystem>
#include <thread>

#include <sqlite3.h>

#include <cstdio>
#include <stdexcept>

namespace deburr::test {

void sql_exec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
  sqlite3_busy_timeout(db, 10000);
  char* error = nullptr;
  const int code = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  const std::string message = error ? error : sqlite3_errmsg(db);
  sqlite3_free(error);
  sqlite3_close(db);
  if (code != SQLITE_OK) throw std::runtime_error(path + ": " + message);
}

void expire_leases(const std::string& path) {
  sql_exec(path, "UPDATE runs SET lease_expires = heartbeat_at WHERE lease_expires IS NOT NULL");
}

bool write_lock_free(const std::string& path) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
  const bool free = sqlite3_exec(db, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr) == SQLITE_OK;
  if (free) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  return free;
}

std::vector<std::string> sql_rows(const std::string& path, const std::string& query) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    throw std::runtime_error("cannot open " + path);
  }
  sqlite3_busy_timeout(db, 10000);
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db, query.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    std::string message = sqlite3_errmsg(db);
    sqlite3_close(db);
    throw std::runtime_error(message);
  }
  std::vector<std::string> rows;
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    std::string row;
    for (int c = 0; c < sqlite3_column_count(stmt); ++c) {
      if (c) row += '|';
      if (sqlite3_column_type(stmt, c) == SQLITE_FLOAT) {
        char buffer[64];
        std::snprintf(buffer, sizeof buffer, "%a", sqlite3_column_double(stmt, c));
        row += buffer;
      } else if (const unsigned char* text = sqlite3_column_text(stmt, c)) {
        row += reinterpret_cast<const char*>(text);
      } else {
        row += "NULL";
      }
    }
    rows.push_back(row);
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return rows;
}

std::string sql_value(const std::string& path, const std::string& query) {
  std::vector<std::string> rows = sql_rows(path, query);
  return rows.empty() ? "" : rows.front();
}

std::vector<std::string> run_content(const std::string& path, int run) {
  const std::string id = std::to_string(run);
  std::vector<std::string> content;
  for (const std::string& query :
       {"SELECT run_id, gen, best, mean, stddev, best_index, evaluated, evaluations, "
        "optimizer_state, best_mean_score, best_min_score, best_cvar_score, validation_best, "
        "validation_best_index FROM generations WHERE run_id = " +
            id + " ORDER BY gen",
        "SELECT * FROM individuals WHERE run_id = " + id + " ORDER BY gen, idx",
        "SELECT * FROM results WHERE run_id = " + id + " ORDER BY gen, idx, case_index",
        "SELECT * FROM held_out_results WHERE run_id = " + id +
            " ORDER BY held_out_set, gen, idx, case_index"}) {
    for (std::string& row : sql_rows(path, query)) {
      // Without the run's id, so that a run compares with one stored under another id.
      content.push_back(row.substr(row.find('|') + 1));
    }
  }
  return content;
}

bool wait_for_count(const std::string& path, const std::string& query, int at_least,
                    std::chrono::seconds within) {
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < deadline) {
    try {
      if (std::filesystem::exists(path)) {
        const std::string value = sql_value(path, query);
        if (!value.empty() && std::stoi(value) >= at_least) return true;
      }
    } catch (const std::exception&) {
      // not created yet
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return false;
}

}  // namespace deburr::test
