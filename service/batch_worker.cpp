#include "batch_worker.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>

#include "service/cluster.hpp"

namespace deburr {

namespace {

bool is_set(const std::atomic<bool>* flag) { return flag && flag->load(); }

// Waits `seconds` by the hooks' clock, returning early once a stop is asked for.
void pause(double seconds, const WorkerHooks& hooks) {
  const Clock& clock = *hooks.clock;
  clock.sleep_until(clock.now() + std::chrono::duration_cast<Clock::TimePoint::duration>(
                                      std::chrono::duration<double>(seconds)),
                    [&hooks] { return is_set(hooks.drain) || is_set(hooks.interrupt); });
}

// The run of a job claimed for the first time, on `threads` if given.
NewRun run_of_job(const std::string& name, const std::string& resolved, const std::string& given,
                  std::optional<int> threads) {
  const nlohmann::json json = nlohmann::json::parse(resolved, nullptr, false);
  if (json.is_discarded()) throw InputError(std::string(kQueuedJobNotJson));
  Job job = job_from_json(json);
  job.name = name;
  if (threads) job.threads = *threads;
  check_new_job(job);
  return new_run_of(job, given);
}

// Lets go of the run of a job whose training ended before it could (it
// failed before training started, or an MPI rank died), so that the run does
// not show as running until its lease expires. A run that training released
// is not held any more, and stays as it is.
void release_run(const std::string& db_path, std::int64_t run, const Lease& lease, RunStatus status,
                 const std::string& reason, const Clock& clock) {
  try {
    Database db(db_path, Database::Access::update);
    RunStore(db, clock).set_status(run, status, reason, lease);
  } catch (const std::exception&) {
    // not held any more, or the database refuses writes
  }
}

// Trains a claimed job, whose run `lease` holds, and says how its turn ended.
JobOutcome work_on(const std::string& db_path, const ClaimedJob& claimed, const Lease& lease,
                   const WorkerOptions& options, const EvaluatorFactory& factory,
                   const WorkerHooks& hooks) {
  TrainingHooks training;
  training.on_start = [&](const StartedRun& started) {
    if (hooks.on_job_start) hooks.on_job_start(claimed, started);
  };
  training.observers = hooks.observers;
  training.drain = hooks.drain;
  training.interrupt = hooks.interrupt;
  training.commit_interval = options.commit_interval;
  training.clock = hooks.clock;
  const ResumeTraining request{std::to_string(claimed.run), options.threads, std::nullopt,
                               options.lease, lease};
  JobOutcome outcome;
  try {
    outcome.summary = train(db_path, request, factory, training);
  } catch (const LeaseLost&) {
    throw;
  } catch (const RankLost&) {
    throw;
  } catch (const std::exception& e) {
    release_run(db_path, claimed.run, lease, RunStatus::failed, std::string("error: ") + e.what(),
                *hooks.clock);
    outcome.state = JobState::failed;
    outcome.reason = e.what();
    return outcome;
  }
  const TrainingSummary& s = *outcome.summary;
  outcome.state = s.cancelled       ? JobState::cancelled
                  : s.interrupted() ? JobState::queued
                                    : JobState::finished;
  if (s.cancelled) outcome.reason = "cancelled while running";
  return outcome;
}

}  // namespace

WorkerSummary run_worker(const std::string& db_path, const WorkerOptions& options,
                         const EvaluatorFactory& factory, const WorkerHooks& hooks) {
  options.lease.validate();
  check_commit_interval(options.commit_interval);
  // A worker takes jobs that were submitted: a file nobody submitted to
  // (a typo of its name) is an error, not a new, empty queue to wait on.
  Database db(db_path, Database::Access::update);
  JobQueue queue(db, *hooks.clock);
  if (hooks.on_start) hooks.on_start();
  WorkerSummary summary;
  while (!options.max_jobs || summary.jobs < *options.max_jobs) {
    if (is_set(hooks.drain) || is_set(hooks.interrupt)) {
      summary.drained = true;
      break;
    }
    const Lease lease = new_lease(options.lease);
    const std::optional<int> threads =
        options.threads ? std::optional(resolved_threads(*options.threads)) : std::nullopt;
    const std::optional<ClaimedJob> claimed = queue.claim_next(
        lease, threads,
        [&options](const std::string& name, const std::string& resolved, const std::string& given) {
          return run_of_job(name, resolved, given, options.threads);
        });
    if (!claimed) {
      if (options.once) break;
      pause(options.poll_seconds, hooks);
      continue;
    }
    ++summary.jobs;
    if (claimed->taken_from) {
      spdlog::info("job {} ({}): taking run {} over from {}, whose lease expired", claimed->id,
                   claimed->name, claimed->run, *claimed->taken_from);
    } else {
      spdlog::info("job {} ({}): run {}, attempt {}", claimed->id, claimed->name, claimed->run,
                   claimed->attempts);
    }
    JobOutcome outcome;
    try {
      outcome = work_on(db_path, *claimed, lease, options, factory, hooks);
    } catch (const RankLost& e) {
      const std::string reason = fmt::format("handed back: {}", e.what());
      release_run(db_path, claimed->run, lease, RunStatus::interrupted, reason, *hooks.clock);
      queue.end(*claimed, JobState::queued, reason);
      throw;
    }
    if (!queue.end(*claimed, outcome.state, outcome.reason)) {
      spdlog::warn(
          "job {}: another worker took it over, or it was cancelled, while this one "
          "held it; this worker's outcome is dropped",
          claimed->id);
      continue;
    }
    if (hooks.on_job_end) hooks.on_job_end(*claimed, outcome);
  }
  return summary;
}

}  // namespace deburr
