#include "clock.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ctime>

namespace deburr {

namespace {

class SystemClock : public Clock {
 public:
  TimePoint now() const override { return std::chrono::system_clock::now(); }
};

}  // namespace

bool Clock::wait_until(TimePoint deadline, std::unique_lock<std::mutex>& lock,
                       std::condition_variable& wake, const std::function<bool()>& done) const {
  constexpr std::chrono::nanoseconds kCheckEvery = std::chrono::milliseconds(20);
  while (!done()) {
    const std::chrono::nanoseconds left = deadline - now();
    if (left <= std::chrono::nanoseconds::zero()) return false;
    wake.wait_for(lock, std::min(left, kCheckEvery));
  }
  return true;
}

bool Clock::sleep_until(TimePoint deadline, const std::function<bool()>& done) const {
  std::mutex mutex;
  std::condition_variable never_notified;
  std::unique_lock lock(mutex);
  return wait_until(deadline, lock, never_notified, done);
}

const Clock& system_clock() {
  static const SystemClock clock;
  return clock;
}

std::string stored_time(Clock::TimePoint time) {
  const auto millis = std::chrono::floor<std::chrono::milliseconds>(time.time_since_epoch());
  const auto whole = std::chrono::floor<std::chrono::seconds>(millis);
  const std::time_t seconds = static_cast<std::time_t>(whole.count());
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", utc.tm_year + 1900,
                     utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                     (millis - whole).count());
}

double epoch_seconds(Clock::TimePoint time) {
  return std::chrono::duration<double>(time.time_since_epoch()).count();
}

}  // namespace deburr
