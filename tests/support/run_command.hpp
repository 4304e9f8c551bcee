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

// Runs deburr with `args` as on a terminal: its standard error is a
// pseudo-terminal (whose output `err` holds, line ends as "\r\n"), of
// `columns` columns if given.
CommandResult run_deburr_on_terminal(const std::vector<std::string>& args,
                                     unsigned short columns = 0);

// Starts deburr with `args` in the background (no shell); stdout and stderr
// go to files in a fresh folder. Collect it with wait_deburr().
struct Background {
  int pid = -1;
  std::string dir;
};
Background start_deburr(const std::vector<std::string>& args);

// Starts `program` with `args` like start_deburr().
Background start_program(const std::string& program, const std::vector<std::string>& args);

// mpirun's arguments for `ranks` ranks of deburr on this host (as root, and
// with more ranks than cores), then `args`: deburr's arguments.
std::vector<std::string> mpirun_args(int ranks, const std::vector<std::string>& args);

// mpirun with `args` (see mpirun_args), in the background.
Background start_mpirun(const std::vector<std::string>& args);

// Runs deburr on `ranks` MPI ranks with `args` and waits for it.
CommandResult run_mpirun(int ranks, const std::vector<std::string>& args);

// Waits for a background deburr and returns its status and output.
CommandResult wait_deburr(Background& process);

// How often `text` occurs in `output`.
int count_of(const std::string& output, const std::string& text);

// How many lines `output` holds (its line ends).
int count_lines(const std::string& output);

// Waits (up to 20 s) until the standard error of a background deburr holds
// `text` at least `times` times; false if it never does.
bool wait_for_output(const Background& process, const std::string& text, int times);

// A fresh, empty temporary directory for one test.
std::string temp_dir();

// Writes `text` to `path`.
void write_file(const std::string& path, const std::string& text);

// The bytes of the file at `path` (empty if it cannot be read).
std::string read_file(const std::string& path);

}  // namespace deburr::test
