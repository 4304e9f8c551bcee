#include "batch_worker.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "service/cluster.hpp"

namespace deburr {

namespace {

bool is_set(const std::atomic<bool>* flag) { return flag && flag->load(); }

// Waits up to `seconds`, returning early once a stop is asked for.
void pause(double seconds, const WorkerHooks& hooks) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until && !is_set(hooks.drain) &&
         !is_set(hooks.interrupt)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// The run of a job claimed for the first time.
NewRun run_of_job(const std::string& name, const std::string& resolved, const std::string& given) {
  const nlohmann::json json = nlohmann::json::parse(resolved, nullptr, false);
  if (json.is_discarded()) throw InputError("the queued job is not valid: it is not JSON");
  Job job = job_from_json(json);
  job.name = name;
  check_new_job(job);
  return new_run_of(job, given);
}

// Marks failed the run of a job that failed before its training started (a
// stored job that does not fit), which would otherwise show as running until
// its lease expired. A run that training marked failed is not held any more,
// and stays as it is.
void release_failed_run(const std::string& db_path, std::int64_t run, const Lease& lease,
                        const std::string& what) {
  try {
    Database db(db_path, Database::Access::update);
    RunStore(db).set_status(run, RunStatus::failed, "error: " + what, lease);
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
    release_failed_run(db_path, claimed.run, lease, e.what());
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
  Database db(db_path, Database::Access::write);
  JobQueue queue(db);
  WorkerSummary summary;
  while (!options.max_jobs || summary.jobs < *options.max_jobs) {
    if (is_set(hooks.drain) || is_set(hooks.interrupt)) {
      summary.drained = true;
      break;
    }
    const Lease lease = new_lease(options.lease);
    const std::optional<ClaimedJob> claimed =
        queue.claim_next(lease, resolved_threads(options.threads.value_or(0)), run_of_job);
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
      queue.end(claimed->id, JobState::queued, fmt::format("handed back: {}", e.what()));
      throw;
    }
    queue.end(claimed->id, outcome.state, outcome.reason);
    if (hooks.on_job_end) hooks.on_job_end(*claimed, outcome);
  }
  return summary;
}

}  // namespace deburr
