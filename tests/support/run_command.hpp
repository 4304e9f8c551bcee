// Running the deburr program from tests, capturing its output and status.
#pragma once

#include <string>
#include <vector>

namespace deburr::test {

struct CommandResult {
  int status = -1;  // exit status, or -1 if it did not exit normally
  std::string out;
  std::string err;
};

// Runs the built deburr binary with `args` (no shell), stdin from /dev/null.
CommandResult run_deburr(const std::vector<std::string>& args);

// A fresh, empty temporary directory for one test.
std::string temp_dir();

// Writes `text` to `path`.
void write_file(const std::string& path, const std::string& text);

}  // namespace deburr::test
