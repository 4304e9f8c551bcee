#include "run_recorder.hpp"

#include <chrono>

namespace deburr {

namespace {
double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

RunRecorder::RunRecorder(RunStore& store, std::int64_t run, Lease lease)
    : store_(store), run_(run), lease_(std::move(lease)), writer_(&RunRecorder::write_loop, this) {}

RunRecorder::~RunRecorder() { stop_writer(); }

void RunRecorder::wait_idle(std::unique_lock<std::mutex>& lock) {
  changed_.wait(lock, [&] { return !pending_ || error_; });
}

void RunRecorder::on_generation(const GenerationRecord& record) {
  const auto start = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_);
  wait_idle(lock);
  blocked_seconds_ += seconds_since(start);
  if (error_) std::rethrow_exception(error_);
  pending_ = record;
  changed_.notify_all();
}

void RunRecorder::write_loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return pending_ || stopping_; });
    if (!pending_) return;
    const GenerationRecord& record = *pending_;
    const std::optional<CommitTime> previous = last_commit_;
    lock.unlock();
    const auto start = std::chrono::steady_clock::now();
    std::exception_ptr error;
    try {
      store_.write_generations(run_, {&record, 1}, previous, lease_);
    } catch (...) {
      error = std::current_exception();
    }
    const double took = seconds_since(start);
    lock.lock();
    if (error) {
      error_ = error;
    } else {
      last_commit_ = CommitTime{record.generation, record.generation, took};
      store_seconds_ += took;
    }
    pending_.reset();
    changed_.notify_all();
  }
}

void RunRecorder::stop_writer() {
  {
    std::unique_lock lock(mutex_);
    if (!writer_.joinable()) return;
    wait_idle(lock);
    stopping_ = true;
    changed_.notify_all();
  }
  writer_.join();
}

void RunRecorder::finish() {
  const auto start = std::chrono::steady_clock::now();
  stop_writer();
  blocked_seconds_ += seconds_since(start);
  if (error_) std::rethrow_exception(error_);
  if (last_commit_) store_.set_store_seconds(run_, *last_commit_, lease_);
}

}  // namespace deburr
