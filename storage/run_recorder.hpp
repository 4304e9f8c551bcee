// RunRecorder: the observer that stores each generation of a run. It commits
// on a writer thread of its own, one generation at a time, while the next
// generation is evaluated: training waits only if the previous commit has
// not finished yet. A storage error stops training at the next generation.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "optimizer/generation_record.hpp"
#include "storage/run_store.hpp"

namespace deburr {

class RunRecorder : public GenerationObserver {
 public:
  // Stores generations of `run`, which `lease` holds.
  RunRecorder(RunStore& store, std::int64_t run, Lease lease);
  ~RunRecorder() override;  // waits for the last commit

  // Hands the generation to the writer (after the previous one is stored);
  // rethrows a storage error of an earlier generation.
  void on_generation(const GenerationRecord& record) override;

  // Waits until every generation is stored, records the last one's storing
  // time, and rethrows any storage error. The store may be used again after.
  void finish();

  double store_seconds() const { return store_seconds_; }      // the writer's time
  double blocked_seconds() const { return blocked_seconds_; }  // training's wait

 private:
  void write_loop();
  void wait_idle(std::unique_lock<std::mutex>& lock);
  void stop_writer();

  RunStore& store_;
  std::int64_t run_;
  Lease lease_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<GenerationRecord> pending_;
  bool stopping_ = false;
  std::exception_ptr error_;
  std::optional<CommitTime> last_commit_;
  double store_seconds_ = 0;
  double blocked_seconds_ = 0;
  std::thread writer_;
};

}  // namespace deburr
