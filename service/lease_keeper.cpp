#include "lease_keeper.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <optional>

#include "storage/run_store.hpp"

namespace deburr {

LeaseKeeper::LeaseKeeper(std::string db_path, std::int64_t run, Lease lease, const Clock& clock)
    : db_path_(std::move(db_path)),
      run_(run),
      lease_(std::move(lease)),
      clock_(clock),
      thread_(&LeaseKeeper::beat, this) {}

LeaseKeeper::~LeaseKeeper() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  stop_changed_.notify_all();
  thread_.join();
}

void LeaseKeeper::beat() {
  const auto period = std::chrono::duration_cast<Clock::TimePoint::duration>(
      std::chrono::duration<double>(lease_.terms.heartbeat_seconds));
  std::optional<Database> db;
  std::optional<RunStore> store;
  std::unique_lock lock(mutex_);
  // The first renewal at once: the lease was given at the claim, and setting
  // up training may have taken part of it.
  Clock::TimePoint next = clock_.now();
  while (!clock_.wait_until(next, lock, stop_changed_, [&] { return stopping_; })) {
    next = clock_.now() + period;
    lock.unlock();
    try {
      if (!db) {
        db.emplace(db_path_, Database::Access::update_checked);
        store.emplace(*db, clock_);
      }
      const RunStore::Renewal renewal = store->renew(run_, lease_);
      if (renewal.cancel_requested) cancel_requested_.store(true);
      if (!renewal.held) {
        // Renewing is over; the thread waits for the stop alone, as a
        // thread that beats does between beats.
        lost_.store(true);
        next = Clock::TimePoint::max();
      }
    } catch (const std::exception& e) {
      // A busy or failing database: the next beat tries again, and if the
      // lease expires meanwhile, the next commit is refused.
      spdlog::warn("run {}: renewing the lease failed ({}); trying again", run_, e.what());
    }
    lock.lock();
  }
}

}  // namespace deburr
