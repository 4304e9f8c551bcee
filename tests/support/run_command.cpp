#include "support/run_command.hpp"

#include <fcntl.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace deburr::test {

namespace {

// In a forked child: runs `program` with `args`, stdin from /dev/null,
// stdout and stderr to `out` and `err`.
[[noreturn]] void exec_program(const std::string& program, const std::vector<std::string>& args,
                               int out, int err) {
  int in = open("/dev/null", O_RDONLY);
  dup2(in, 0);
  dup2(out, 1);
  dup2(err, 2);
  std::vector<char*> argv;
  std::string binary = program;
  argv.push_back(binary.data());
  std::vector<std::string> copies = args;
  for (std::string& a : copies) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(binary.c_str(), argv.data());
  _exit(127);
}

std::string slurp(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace

Background start_deburr(const std::vector<std::string>& args) {
  return start_program(DEBURR_BINARY, args);
}

std::vector<std::string> mpirun_args(int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> all = {"--allow-run-as-root", "--oversubscribe", "-np",
                                  std::to_string(ranks), DEBURR_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  return all;
}

Background start_mpirun(const std::vector<std::string>& args) {
  return start_program(DEBURR_MPIEXEC, args);
}

CommandResult run_mpirun(int ranks, const std::vector<std::string>& args) {
  Background process = start_mpirun(mpirun_args(ranks, args));
  return wait_deburr(process);
}

Background start_program(const std::string& program, const std::vector<std::string>& args) {
  Background process{-1, temp_dir()};
  std::string out_path = process.dir + "/out", err_path = process.dir + "/err";
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    exec_program(program, args, open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
                 open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644));
  }
  process.pid = pid;
  return process;
}

CommandResult wait_deburr(Background& process) {
  int wstatus = 0;
  waitpid(process.pid, &wstatus, 0);
  CommandResult result;
  result.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  result.out = slurp(process.dir + "/out");
  result.err = slurp(process.dir + "/err");
  std::filesystem::remove_all(process.dir);
  process.pid = -1;
  return result;
}

int count_of(const std::string& output, const std::string& text) {
  int count = 0;
  for (std::size_t at = output.find(text); at != std::string::npos;
       at = output.find(text, at + text.size())) {
    ++count;
  }
  return count;
}

int count_lines(const std::string& output) {
  return static_cast<int>(std::count(output.begin(), output.end(), '\n'));
}

bool wait_for_output(const Background& process, const std::string& text, int times) {
  for (int i = 0; i < 100000; ++i) {
    if (count_of(slurp(process.dir + "/err"), text) >= times) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return false;
}

CommandResult run_deburr(const std::vector<std::string>& args) {
  Background process = start_deburr(args);
  return wait_deburr(process);
}

CommandResult run_deburr_on_terminal(const std::vector<std::string>& args, unsigned short columns) {
  int terminal = -1, side = -1;
  winsize size{};
  size.ws_row = 24;
  size.ws_col = columns;
  if (openpty(&terminal, &side, nullptr, nullptr, columns > 0 ? &size : nullptr) != 0) {
    throw std::runtime_error("openpty failed");
  }
  const std::string dir = temp_dir(), out_path = dir + "/out";
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(terminal);
    exec_program(DEBURR_BINARY, args, open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
                 side);
  }
  close(side);
  // Read until the program's end closes the terminal (EIO), so that it never
  // waits for room to write.
  CommandResult result;
  char chunk[4096];
  for (ssize_t n; (n = read(terminal, chunk, sizeof chunk)) > 0;) result.err.append(chunk, n);
  close(terminal);
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  result.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  result.out = slurp(out_path);
  std::filesystem::remove_all(dir);
  return result;
}

std::string temp_dir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "deburr-test-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream file(path);
  file << text;
}

std::string read_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace deburr::test
