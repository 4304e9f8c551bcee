// Reading (and, to stage a case, changing) a results database directly from
// tests, as a user would with sqlite3.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace deburr::test {

// Every row of `query` on the database at `path`, columns joined by '|';
// REAL values are printed in hexadecimal, so equal text means equal bits.
std::vector<std::string> sql_rows(const std::string& path, const std::string& query);

// The single value of a one-row, one-column query, as text.
std::string sql_value(const std::string& path, const std::string& query);

// Runs `sql` (statements without results) on the database at `path`,
// opened for writing; throws with SQLite's message if it fails.
void sql_exec(const std::string& path, const std::string& sql);

// Whether a write transaction on the database at `path` can begin now, with
// no wait: no other connection holds SQLite's write lock.
bool write_lock_free(const std::string& path);

// Ends every lease in the database at `path` at its holder's last
// heartbeat: what the timeout of a killed or paused holder does once it
// passes, without waiting for it.
void expire_leases(const std::string& path);

// The stored content of a run that must not depend on threads, timing or
// interruptions: its generations, individuals and results, without timings
// and without the run's id.
std::vector<std::string> run_content(const std::string& path, int run);

// Waits (up to `within`) until `query` on the database at `path`, which may
// not exist yet, returns a number >= `at_least`; false if it never does.
bool wait_for_count(const std::string& path, const std::string& query, int at_least,
                    std::chrono::seconds within = std::chrono::seconds(10));

}  // namespace deburr::test
