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
  auto count = [this](int change) {
    const std::lock_guard counting(mutex_);
    waiters_ += change;
    waiters_changed_.notify_all();
  };
  count(+1);
  const bool result = Clock::wait_until(deadline, lock, wake, done);
  count(-1);
  return result;
}

bool TestClock::await_waiters(int count) const {
  std::unique_lock lock(mutex_);
  return waiters_changed_.wait_for(lock, std::chrono::seconds(30),
                                   [&] { return waiters_ >= count; });
}

}  // namespace deburr::test
