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

  // Counts itself among the waits begun, then waits.
  bool wait_until(TimePoint deadline, std::unique_lock<std::mutex>& lock,
                  std::condition_variable& wake, const std::function<bool()>& done) const override;

  // How many waits on this clock have begun so far.
  int waits_begun() const;

  // Waits (up to 30 s, then false) until `count` waits on this clock have
  // begun: a thread that waits on it has done what came before its wait. So
  // a test that moves the clock past a thread's deadline knows that the
  // thread has acted on it once that thread's next wait has begun.
  bool await_waits_begun(int count) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable waits_changed_;
  TimePoint now_ = kStart;
  mutable int waits_begun_ = 0;
};

}  // namespace deburr::test
