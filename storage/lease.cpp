#include "lease.hpp"

#include <unistd.h>

#include <cmath>
#include <random>

#include "core/input_error.hpp"

namespace deburr {

namespace {

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown-host";
  return name;
}

}  // namespace

void LeaseTerms::validate() const {
  if (!(heartbeat_seconds > 0 && heartbeat_seconds <= kMaxLeaseSeconds)) {
    throw InputError("the heartbeat period must be more than 0 s and at most a day (86400 s)");
  }
  if (!(timeout_seconds <= kMaxLeaseSeconds)) {
    throw InputError("the lease timeout must be at most a day (86400 s)");
  }
  if (timeout_seconds <= heartbeat_seconds) {
    throw InputError("the lease timeout (" + std::to_string(timeout_seconds) +
                     " s) must be longer than the heartbeat period (" +
                     std::to_string(heartbeat_seconds) +
                     " s), or a live holder would lose its run between two heartbeats");
  }
}

Lease new_lease(const LeaseTerms& terms) {
  std::random_device entropy;
  const std::uint64_t random = (static_cast<std::uint64_t>(entropy()) << 32) | entropy();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(random));
  return {host_name() + ":" + std::to_string(getpid()) + ":" + hex, terms};
}

}  // namespace deburr
