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
    std::optional<double> previous = last_seconds_;
    lock.unlock();
    const auto start = std::chrono::steady_clock::now();
    std::exception_ptr error;
    try {
      store_.write_generation(run_, record, previous, lease_);
    } catch (...) {
      error = std::current_exception();
    }
    const double took = seconds_since(start);
    lock.lock();
    if (error) {
      error_ = error;
    } else {
      last_gen_ = record.generation;
      last_seconds_ = took;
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
  if (last_gen_ && last_seconds_)
    store_.set_store_seconds(run_, *last_gen_, *last_seconds_, lease_);
}

}  // namespace deburr
