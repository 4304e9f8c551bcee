// LeaseKeeper: the heartbeat of a run's lease holder. A thread of its own
// renews the lease every heartbeat period of its clock, through a database
// connection of its own, and notes when the lease was lost (the holder was paused or cut
// off past the timeout), after which it renews no more, or the run's job was
// asked to be cancelled; training asks at every generation boundary. Every
// beat ends in a wait on the clock, so a test clock can tell when one is done.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "storage/clock.hpp"
#include "storage/lease.hpp"

namespace deburr {

class LeaseKeeper {
 public:
  LeaseKeeper(std::string db_path, std::int64_t run, Lease lease,
              const Clock& clock = system_clock());
  ~LeaseKeeper();  // stops the heartbeat; the lease stays until released or expired
  LeaseKeeper(const LeaseKeeper&) = delete;
  LeaseKeeper& operator=(const LeaseKeeper&) = delete;

  bool lost() const { return lost_.load(); }
  bool cancel_requested() const { return cancel_requested_.load(); }

 private:
  void beat();

  std::string db_path_;
  std::int64_t run_;
  Lease lease_;
  const Clock& clock_;
  std::atomic<bool> lost_{false}, cancel_requested_{false};
  std::mutex mutex_;
  std::condition_variable stop_changed_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace deburr
