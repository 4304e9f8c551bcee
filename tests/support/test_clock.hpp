// A clock a test holds (storage/clock.hpp): it stands still until the test
// moves it on, so that a lease expires, a heartbeat falls due or a worker
// looks at its queue again exactly when the test says.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

#include "storage/clock.hpp"

namespace deburr::test {

class TestClock : public Clock {
 public:
  // 2024-01-01T00:00:00.000Z.
  static constexpr TimePoint kStart{std::chrono::seconds(1704067200)};

  TimePoint now() const override;

  // Moves the clock on by `seconds` (whole milliseconds).
  void advance(double seconds);

  // Counts itself among the waits under way while it waits.
  bool wait_until(TimePoint deadline, std::unique_lock<std::mutex>& lock,
                  std::condition_variable& wake, const std::function<bool()>& done) const override;

  // Waits (up to 30 s, then false) until `count` waits on this clock are
  // under way: the threads that wait on it have reached their waits.
  bool await_waiters(int count) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable waiters_changed_;
  TimePoint now_ = kStart;
  mutable int waiters_ = 0;
};

}  // namespace deburr::test
