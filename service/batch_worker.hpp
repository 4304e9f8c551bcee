// A batch worker: takes the next job from the queue of a results database
// (the highest priority, the oldest of those), trains it through the
// training service under a lease, records how it ended, and takes the next.
// A job whose worker died is taken over once its lease expires, and resumes
// from its last stored generation; the result is the same as uninterrupted.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "service/training_service.hpp"
#include "storage/job_queue.hpp"

namespace deburr {

struct WorkerOptions {
  std::optional<int> threads;   // per rank under MPI; default: each job's own
  bool once = false;            // stop when no job is waiting, instead of polling
  std::optional<int> max_jobs;  // stop after this many jobs
  LeaseTerms lease;
  double poll_seconds = 1;                          // the wait between two looks at an empty queue
  double commit_interval = kDefaultCommitInterval;  // see TrainingHooks
};

// How a job's turn with this worker ended.
struct JobOutcome {
  JobState state = JobState::finished;  // queued: handed back, resumable
  std::string reason;                   // for a failed one
  std::optional<TrainingSummary> summary;
};

struct WorkerHooks {
  std::function<void()> on_start;  // the results file is open, no job taken yet
  std::function<void(const ClaimedJob&, const StartedRun&)> on_job_start;
  std::function<void(const ClaimedJob&, const JobOutcome&)> on_job_end;
  std::vector<GenerationObserver*> observers;  // told of every generation of every job
  // Set to drain: the job at hand stops at its next generation boundary, is
  // handed back to the queue (resumable) and the worker stops.
  const std::atomic<bool>* drain = nullptr;
  // Set to stop within the passes in flight (the generation in flight is
  // discarded); the job is handed back too.
  const std::atomic<bool>* interrupt = nullptr;
  // What the leases, the stored times and the wait between two looks at an
  // empty queue go by (never null).
  const Clock* clock = &system_clock();
};

struct WorkerSummary {
  int jobs = 0;          // jobs this worker had a turn with
  bool drained = false;  // stopped by the drain or the interrupt
};

// Works the queue of the results database at `db_path` until it is empty
// (with `once`), `max_jobs` were taken, or the drain is set. A job that fails
// is marked failed with its reason, and the worker goes on. LeaseLost (this
// worker was paused past its lease, and its job may be another's now) and
// RankLost (an MPI rank died) end the worker. The file must exist
// (StorageError otherwise): a worker never creates one.
WorkerSummary run_worker(const std::string& db_path, const WorkerOptions& options,
                         const EvaluatorFactory& factory, const WorkerHooks& hooks = {});

}  // namespace deburr
