#include "support/test_clock.hpp"

#include <cmath>

namespace deburr::test {

Clock::TimePoint TestClock::now() const {
  const std::lock_guard lock(mutex_);
  return now_;
}

void TestClock::advance(double seconds) {
  const std::lock_guard lock(mutex_);
  now_ += std::chrono::milliseconds(std::llround(seconds * 1000));
}

bool TestClock::wait_until(TimePoint deadline, std::unique_lock<std::mutex>& lock,
                           std::condition_variable& wake, const std::function<bool()>& done) const {
  {
    const std::lock_guard counting(mutex_);
    ++waits_begun_;
    waits_changed_.notify_all();
  }
  return Clock::wait_until(deadline, lock, wake, done);
}

int TestClock::waits_begun() const {
  const std::lock_guard lock(mutex_);
  return waits_begun_;
}

bool TestClock::await_waits_begun(int count) const {
  std::unique_lock lock(mutex_);
  return waits_changed_.wait_for(lock, std::chrono::seconds(30),
                                 [&] { return waits_begun_ >= count; });
}

}  // namespace deburr::test
