// Training runs, new and continued: the one entry point that every front end
// (the command line, MPI rank 0, a batch worker) starts or resumes a run
// through. It creates or claims the run, restores its stored state, trains
// with an evaluator from the factory, commits every generation, and returns
// what happened.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "optimizer/generation_record.hpp"
#include "optimizer/job.hpp"
#include "optimizer/training.hpp"
#include "service/evaluator_factory.hpp"
#include "storage/commit_interval.hpp"
#include "storage/lease.hpp"
#include "storage/run_store.hpp"

namespace deburr {

// A new run of `job`. `job_as_given` is stored beside the resolved job: the
// job file's text and the overrides, as the user wrote them.
// The run is held by a lease with `lease` terms while it trains.
struct NewTraining {
  Job job;
  std::string job_as_given;
  LeaseTerms lease;
};

// Continues the run `run` (an id or a name) from its last stored generation,
// with other threads or another backend if given (results do not change).
// `held` is a lease the caller already holds on the run (a batch worker's
// claim); without one, the run is claimed with a new lease of `lease` terms,
// which a live lease of another holder refuses.
struct ResumeTraining {
  std::string run;
  std::optional<int> threads;
  std::optional<Backend> backend;
  LeaseTerms lease;
  std::optional<Lease> held;
};

using TrainingRequest = std::variant<NewTraining, ResumeTraining>;

// The run as training starts on it.
struct StartedRun {
  std::int64_t id = 0;
  std::string name;
  const Job* job = nullptr;
  std::optional<int> continues_after;  // the last stored generation, when resuming
  EvaluatorInfo evaluator;
};

struct TrainingHooks {
  // Called once the run is created or claimed and nothing can refuse it any
  // more, before its first generation.
  std::function<void(const StartedRun&)> on_start;
  // Told of every generation, after the storing observer.
  std::vector<GenerationObserver*> observers;
  // Set (by a signal handler, say) to stop within the passes in flight; the
  // generation in flight is discarded, and the run is resumable.
  const std::atomic<bool>* interrupt = nullptr;
  // Set to stop at the next generation boundary: the generation in flight is
  // finished and stored first. The run is resumable.
  const std::atomic<bool>* drain = nullptr;
  // The longest the writer waits to commit generations together [s]
  // (RunRecorder): a kill -9 loses at most about this much training, a stop
  // by the interrupt or the drain nothing.
  double commit_interval = kDefaultCommitInterval;
  // What the lease, its heartbeat and the stored times go by (never null).
  const Clock* clock = &system_clock();
};

struct TrainingSummary {
  std::int64_t run = 0;
  std::string name;
  std::string objective;
  StopReason stop_reason = StopReason::max_generations;
  bool cancelled = false;                   // stopped (interrupted) because its job was cancelled
  std::optional<int> discarded_generation;  // cut short by the interrupt
  std::optional<int> last_generation;       // none: stopped before generation 0
  long evaluations = 0;                     // of the run's stored generations
  long session_evaluations = 0;             // ... of them evaluated by this session
  std::optional<StoredIndividual> best_initial;  // the best of generation 0
  std::optional<StoredIndividual> best;          // the best of the run (its selected rules)
  std::optional<StoredHeldOut> test;             // ... scored on the test set at the end
  double wall_seconds = 0;                       // this session's training
  double store_blocked_seconds = 0;              // ... spent waiting for storing
  double writer_seconds = 0;                     // the writer thread's time
  EvaluatorInfo evaluator;

  bool interrupted() const { return stop_reason == StopReason::interrupted; }
  // The share of the wall time that training waited for storing.
  double storage_share() const {
    return wall_seconds > 0 ? store_blocked_seconds / wall_seconds : 0;
  }
};

// Refuses (InputError) a job that cannot start a run: an invalid value, a
// bad name, a case that cannot be read.
void check_new_job(const Job& job);

// The stored form of a new run of `job`, given as `job_as_given`.
NewRun new_run_of(const Job& job, const std::string& job_as_given);

// Trains the run `request` names in the results database at `db_path`
// (created for a new run if missing) until a stop criterion holds, the
// interrupt or the drain is set, or the run's job is cancelled. Refusals (a
// bad job, a finished run, a run another process holds) are InputError with
// the file unchanged, or not created. A lost lease is LeaseLost, with nothing
// written after the loss. Any other error during training marks the run
// failed (resumable) and is rethrown.
TrainingSummary train(const std::string& db_path, const TrainingRequest& request,
                      const EvaluatorFactory& factory, const TrainingHooks& hooks = {});

}  // namespace deburr
