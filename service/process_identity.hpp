// ProcessIdentity: a process named so that neither a reused PID nor a reboot
// passes for it: the host, the boot, the PID and the process's start time
// since boot. The MPI world names its ranks so, to tell a rank that died.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace deburr {

struct ProcessIdentity {
  std::string host;  // gethostname()
  std::string boot;  // /proc/sys/kernel/random/boot_id
  std::int64_t pid = 0;
  std::uint64_t start = 0;  // start time in clock ticks since boot (/proc/PID/stat, field 22)

  bool operator==(const ProcessIdentity&) const = default;
};

// This process.
ProcessIdentity this_process();

// Whether `process` may still be running: true while a process with its PID,
// boot and start time exists on this host, and for a process on another
// host, which cannot be checked from here.
bool process_alive(const ProcessIdentity& process);

// The start time of process `pid` in clock ticks since boot, or nothing when
// there is no such process.
std::optional<std::uint64_t> process_start_time(std::int64_t pid);

}  // namespace deburr
