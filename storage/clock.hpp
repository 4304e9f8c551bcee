// Clock: where storage and the services above it take "now" from: the lease
// expiries and heartbeats, the times a job was submitted, started and ended,
// a generation committed, and the waits of a lease holder's heartbeat and of
// a worker's look at an empty queue. The system clock in normal use; a test
// holds a clock of its own and moves it on, so that a lease expires when the
// test says, not when a sleep has lasted long enough.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>

namespace deburr {

class Clock {
 public:
  using TimePoint = std::chrono::system_clock::time_point;

  virtual ~Clock() = default;

  virtual TimePoint now() const = 0;

  // Waits until this clock reads `deadline` or `done()` holds, and returns
  // done(). `lock` (held on entry and on return) guards what done() reads;
  // it is released while waiting. done() is checked at once when `wake` is
  // notified, and otherwise every 20 ms (a flag a signal handler sets cannot
  // notify), as is the clock.
  virtual bool wait_until(TimePoint deadline, std::unique_lock<std::mutex>& lock,
                          std::condition_variable& wake, const std::function<bool()>& done) const;

  // As wait_until(), for a done() that reads atomic flags alone.
  bool sleep_until(TimePoint deadline, const std::function<bool()>& done) const;
};

// The system's clock (UTC), shared by every user.
const Clock& system_clock();

// A time as the text columns store it: ISO 8601, UTC, to the millisecond
// ("2024-05-01T12:00:00.250Z"), as SQLite's strftime('%Y-%m-%dT%H:%M:%fZ').
std::string stored_time(Clock::TimePoint time);

// A time as lease expiries and heartbeats are stored: seconds since 1970 (UTC).
double epoch_seconds(Clock::TimePoint time);

}  // namespace deburr
