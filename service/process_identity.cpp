#include "process_identity.hpp"

#include <unistd.h>

#include <fstream>
#include <iterator>
#include <sstream>

namespace deburr {

namespace {

std::string first_line(const char* path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return {};
  return name;
}

}  // namespace

std::optional<std::uint64_t> process_start_time(std::int64_t pid) {
  if (pid <= 0) return std::nullopt;
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  if (!in) return std::nullopt;
  const std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Field 2, the command, is in parentheses and may hold spaces or ')': the
  // fields after the last ')' start with field 3; the start time is field 22.
  const std::size_t close = stat.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(stat.substr(close + 1));
  std::string field;
  for (int index = 3; index < 22; ++index) fields >> field;
  std::uint64_t start = 0;
  if (!(fields >> start)) return std::nullopt;
  return start;
}

ProcessIdentity this_process() {
  ProcessIdentity process;
  process.host = host_name();
  process.boot = first_line("/proc/sys/kernel/random/boot_id");
  process.pid = getpid();
  process.start = process_start_time(process.pid).value_or(0);
  return process;
}

bool process_alive(const ProcessIdentity& process) {
  if (process.host != host_name()) return true;
  if (process.boot != first_line("/proc/sys/kernel/random/boot_id")) return false;
  return process_start_time(process.pid) == process.start;
}

}  // namespace deburr
