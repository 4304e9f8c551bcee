// Leases: a run in training is held by one process at a time. The holder is
// named by an owner token (its host, its PID and a random part) and holds the
// run until an expiry that its heartbeat keeps moving on. A holder that stops
// renewing (killed, paused, cut off with its machine) loses the run when the
// lease expires, and another process may then take it over. Every write of a
// holder checks, in the same transaction, that it still holds the lease
// (fencing): a holder that comes back late writes nothing.
#pragma once

#include <string>

#include "storage/database.hpp"

namespace deburr {

// The range --heartbeat and --lease-timeout take [s]: at most a day.
inline constexpr double kMinLeaseSeconds = 0.001;
inline constexpr double kMaxLeaseSeconds = 86400;

struct LeaseTerms {
  double heartbeat_seconds = 5;  // how often the holder renews
  double timeout_seconds = 30;   // how long a renewal holds

  // Throws InputError unless 0 < heartbeat < timeout <= a day.
  void validate() const;
};

struct Lease {
  std::string owner;  // "host:pid:random"
  LeaseTerms terms;
};

// A lease with a fresh owner token for this process.
Lease new_lease(const LeaseTerms& terms);

// The holder of a run no longer holds its lease: it expired (the holder was
// paused or cut off for longer than the timeout) and may be another's now.
class LeaseLost : public StorageError {
 public:
  using StorageError::StorageError;
};

}  // namespace deburr
