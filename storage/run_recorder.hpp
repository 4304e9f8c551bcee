// RunRecorder: stores each generation of a run. Training hands it
// generations without waiting; a writer thread of its own commits them in
// groups: every generation waiting, in one transaction, at most once per
// commit interval (from the start of one commit to the next, and from the
// recorder's start to the first), so that a run of short generations pays
// for a transaction a few times a second instead of once a generation.
// A generation longer than the interval is committed as soon as it is
// handed over. Stopping (finish(), or the destructor) commits what waits at
// once. A storage error stops training at the next generation; nothing is
// committed after it. docs/SCHEMA.md: what a kill can lose.
//
// The writer has a connection of its own, on which SQLite leaves out its
// per-row checks of foreign keys and of the fail_reason CHECK (a quarter of a
// row's cost): it inserts only rows this program made, every parent before
// its children in the same transaction, after checking that the run exists
// and is held (the lease check).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "storage/commit_interval.hpp"
#include "storage/run_store.hpp"

namespace deburr {

// A group is committed early once it holds this many individuals, and
// training waits while one that full is waiting: this bounds the memory of
// the generations waiting (about 50 MB of one-case generations) however
// long the interval.
inline constexpr std::size_t kMaxGroupIndividuals = 100000;

class RunRecorder {
 public:
  // Stores generations of `run`, which `lease` holds, in the results database
  // at `path` (which this process has opened and checked), committing at most
  // once every `commit_interval` seconds (0: whenever the writer is free),
  // the lease checked and the commit times stored by `clock`.
  // The writer opens the file again for itself; if it cannot, the error is
  // a storage error like a failed commit's.
  RunRecorder(const std::string& path, std::int64_t run, Lease lease,
              double commit_interval = kDefaultCommitInterval, const Clock& clock = system_clock());
  ~RunRecorder();  // commits what waits, and waits for it

  // Queues the generation (the next of the run) for the writer; rethrows
  // the storage error of an earlier commit.
  void add(StoredGeneration generation);

  // Commits every generation still waiting, records the last commit's time,
  // and rethrows any storage error.
  void finish();

  double store_seconds() const { return store_seconds_; }      // the writer's time
  double blocked_seconds() const { return blocked_seconds_; }  // training's wait

 private:
  void write_loop();
  void stop_writer();
  bool full() const;  // under the lock

  std::string path_;
  const Clock& clock_;
  std::optional<Database> db_;  // the writer's, opened by the writer thread
  std::optional<RunStore> store_;
  std::int64_t run_;
  Lease lease_;
  std::chrono::steady_clock::duration interval_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<StoredGeneration> waiting_;
  std::size_t waiting_individuals_ = 0;
  bool stopping_ = false;
  std::exception_ptr error_;
  std::optional<CommitTime> last_commit_;
  double store_seconds_ = 0;
  double blocked_seconds_ = 0;
  std::thread writer_;
};

}  // namespace deburr
