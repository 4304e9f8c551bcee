#include "run_recorder.hpp"

namespace deburr {

namespace {

// Commit intervals and store times are measured, not stored: by the steady clock.
using Steady = std::chrono::steady_clock;

double seconds_since(Steady::time_point start) {
  return std::chrono::duration<double>(Steady::now() - start).count();
}

// `db` without SQLite's per-row checks of what the writer inserts (see the
// header). Both pragmas change how statements are compiled, so they are set
// once, before the first statement.
Database& without_row_checks(Database& db) {
  db.exec("PRAGMA foreign_keys = OFF");
  db.exec("PRAGMA ignore_check_constraints = ON");
  return db;
}

}  // namespace

RunRecorder::RunRecorder(const std::string& path, std::int64_t run, Lease lease,
                         double commit_interval, const Clock& clock)
    : path_(path),
      clock_(clock),
      run_(run),
      lease_(std::move(lease)),
      interval_(std::chrono::duration_cast<Steady::duration>(
          std::chrono::duration<double>(commit_interval))),
      writer_(&RunRecorder::write_loop, this) {}

RunRecorder::~RunRecorder() { stop_writer(); }

bool RunRecorder::full() const { return waiting_individuals_ >= kMaxGroupIndividuals; }

void RunRecorder::add(StoredGeneration generation) {
  const auto start = Steady::now();
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return !full() || error_; });
  blocked_seconds_ += seconds_since(start);
  if (error_) std::rethrow_exception(error_);
  // The writer sleeps until the interval is over; it is woken only when the
  // first generation of a group arrives or a group fills up.
  const bool wake = waiting_.empty();
  waiting_individuals_ += generation.individuals.size();
  waiting_.push_back(std::move(generation));
  if (wake || full()) changed_.notify_all();
}

void RunRecorder::write_loop() {
  // Opened here, beside the first generation's evaluation, not before it.
  try {
    db_.emplace(path_, Database::Access::update_checked);
    store_.emplace(without_row_checks(*db_), clock_);
  } catch (...) {
    const std::lock_guard lock(mutex_);
    error_ = std::current_exception();
    changed_.notify_all();
    return;
  }
  std::vector<StoredGeneration> group;
  Steady::time_point next_commit = Steady::now() + interval_;
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait_until(lock, next_commit, [&] { return stopping_ || full(); });
    changed_.wait(lock, [&] { return stopping_ || !waiting_.empty(); });
    if (waiting_.empty()) return;  // stopping, and everything is stored
    group.swap(waiting_);
    waiting_individuals_ = 0;
    const std::optional<CommitTime> previous = last_commit_;
    changed_.notify_all();  // training may wait for room
    lock.unlock();
    const auto start = Steady::now();
    next_commit = start + interval_;
    std::exception_ptr error;
    try {
      store_->write_generations(run_, group, previous, lease_);
    } catch (...) {
      error = std::current_exception();
    }
    const CommitTime committed{group.front().gen, group.back().gen, seconds_since(start)};
    group.clear();
    lock.lock();
    if (error) {
      // What waits cannot be stored after the generations that were not:
      // the run resumes from its last commit.
      error_ = error;
      changed_.notify_all();
      return;
    }
    last_commit_ = committed;
    store_seconds_ += committed.seconds;
  }
}

void RunRecorder::stop_writer() {
  {
    std::unique_lock lock(mutex_);
    if (!writer_.joinable()) return;
    stopping_ = true;
    changed_.notify_all();
  }
  writer_.join();
}

void RunRecorder::finish() {
  const auto start = Steady::now();
  stop_writer();
  blocked_seconds_ += seconds_since(start);
  if (error_) std::rethrow_exception(error_);
  if (last_commit_) store_->set_store_seconds(run_, *last_commit_, lease_);
}

}  // namespace deburr
