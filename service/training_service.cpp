#include "training_service.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>

#include "core/input_error.hpp"
#include "service/held_out_scoring.hpp"
#include "service/lease_keeper.hpp"
#include "service/run_lookup.hpp"
#include "service/stored_generations.hpp"

namespace deburr {

namespace {

const std::atomic<bool> kNeverInterrupted{false};

// Marks the run failed with the error that ended it, as far as the database
// lets it: after a storage error (a full disk) the status may not be writable
// either, and then the original error, rethrown by the caller, is the one to
// report. The run stays resumable from its last stored generation.
void mark_failed(RunStore& store, RunRecorder& recorder, std::int64_t run, const Lease& lease,
                 const std::string& what) {
  try {
    recorder.finish();  // the generations waiting, if the database takes them
  } catch (const std::exception&) {
    // already reported by the error being handled
  }
  try {
    store.set_status(run, RunStatus::failed, "error: " + what, lease);
  } catch (const std::exception&) {
    // the database refuses writes, or the lease is lost: the run keeps its last status
  }
}

// Refuses to resume a run that is finished, or whose stored generations
// changed since they were restored (a holder committed one meanwhile).
void check_resumable(const RunInfo& run, std::size_t restored) {
  if (run.status == RunStatus::finished) {
    throw InputError(fmt::format("run {} is finished ({}): there is nothing to resume", run.id,
                                 run.stop_reason));
  }
  if (static_cast<std::size_t>(run.generations) != restored) {
    throw InputError(fmt::format(
        "run {} stored a generation while it was being restored: another process trains it",
        run.id));
  }
}

// What train() works on once the request is understood.
struct Session {
  std::int64_t run;
  std::string name;
  Job job;
  int threads;  // as asked for: 0 lets every rank take its own default
  Backend backend;
  Lease lease;
  // For a resumed run: claims it (given how many generations were restored),
  // or throws to refuse.
  std::function<void(std::size_t restored)> claim;
};

// Scores the run's selected rules on its test set and stores the scores;
// nothing when the interrupt cut the scoring short (the run is then
// interrupted, and its resume scores them).
std::optional<StoredHeldOut> score_test(RunStore& store, const Session& session, int case_count,
                                        const EvaluatorFactory& factory,
                                        const std::atomic<bool>& interrupt) {
  const std::optional<StoredIndividual> selected = store.best_individual(session.run, case_count);
  if (!selected) return std::nullopt;  // stopped before generation 0
  HeldOutEvaluation test(session.job, session.job.test, factory, session.backend, session.threads,
                         &interrupt);
  StoredHeldOut scored{selected->gen, test.score(*selected)};
  if (interrupt.load()) return std::nullopt;
  store.store_test(session.run, scored, &session.lease);
  return scored;
}

TrainingSummary train_session(RunStore& store, const Session& session,
                              const EvaluatorFactory& factory, const TrainingHooks& hooks) {
  const Job& job = session.job;
  const std::atomic<bool>& interrupt = hooks.interrupt ? *hooks.interrupt : kNeverInterrupted;
  Problem problem = make_problem(job);  // epoch 0's training set; a resampling run's changes
  std::unique_ptr<Optimizer> optimizer = make_optimizer(job);

  // Restored before the claim, so that stored rows that do not fit refuse
  // the run with the file unchanged.
  const std::vector<GenerationSummary> stored = store.generations(session.run);
  std::optional<GenerationRecord> last;
  std::vector<double> history, validation_history;
  if (!stored.empty()) {
    for (const GenerationSummary& g : stored) {
      history.push_back(g.best);
      if (g.validation_best) validation_history.push_back(*g.validation_best);
    }
    last = generation_record(
        store.load_generation(session.run, stored.back().gen, problem.case_count()));
  }
  Evaluator evaluator = factory.make(job, problem, session.backend, session.threads, &interrupt);
  std::optional<HeldOutEvaluation> validation_set;
  std::optional<ValidationSet> validation;
  if (!job.validation.empty()) {
    validation_set.emplace(job, job.validation, factory, session.backend, session.threads,
                           &interrupt);
    validation.emplace(ValidationSet{validation_set->problem(), validation_set->evaluator(),
                                     job.validation_top_k});
  }
  const Resampling resampling{job.resample, [&](int epoch) {
                                const Job resampled = epoch_job(job, epoch);
                                problem = make_problem(resampled);
                                evaluator.problem_changed(resampled);
                              }};
  Trainer trainer(*optimizer, *evaluator.evaluator, problem, job.stop,
                  validation ? &*validation : nullptr, job.resample > 0 ? &resampling : nullptr);
  if (last) {
    try {
      trainer.resume_after(history, std::move(*last), validation_history);
    } catch (const std::invalid_argument& e) {  // stored rows that do not fit the job
      throw StorageError(fmt::format(
          "results database '{}' is damaged: run {} cannot continue from generation {} ({})",
          store.path(), session.run, stored.back().gen, e.what()));
    }
  }
  if (session.claim) session.claim(stored.size());
  // Which ranks and threads evaluate this session's generations: a resumed
  // run may use others than its train did.
  const EvaluatorInfo& info = evaluator.info;
  RunSession evaluated_on;
  evaluated_on.first_gen = static_cast<int>(stored.size());
  evaluated_on.backend = enum_name(info.backend);
  evaluated_on.ranks = info.ranks;
  evaluated_on.threads = info.threads;
  store.add_session(session.run, evaluated_on, session.lease);
  LeaseKeeper keeper(store.path(), session.run, session.lease, *hooks.clock);
  StartedRun started{session.run, session.name, &job, std::nullopt, evaluator.info};
  if (!stored.empty()) {
    started.continues_after = stored.back().gen;
    spdlog::info("run {}: continuing after generation {} ({} stored)", session.run,
                 stored.back().gen, stored.size());
  }
  spdlog::info("run {}: {} on {} with {}", session.run, enum_name(job.optimizer),
               fmt::join(case_labels(job.cases), ", "), evaluator.info.text());
  if (job.resample > 0 && job.validation.empty()) {
    spdlog::warn(
        "run {}: resample without a validation set: the run's best compares training fitness "
        "on different sets; add validation = [...] to select on one set",
        session.run);
  }
  if (hooks.on_start) hooks.on_start(started);

  RunRecorder recorder(store.path(), session.run, session.lease, hooks.commit_interval,
                       *hooks.clock);
  RecordingObserver recording(recorder);
  std::vector<GenerationObserver*> observers = {&recording};
  observers.insert(observers.end(), hooks.observers.begin(), hooks.observers.end());
  auto stop_before_next = [&keeper, drain = hooks.drain] {
    return keeper.lost() || keeper.cancel_requested() || (drain && drain->load());
  };
  const auto start = std::chrono::steady_clock::now();
  TrainingSummary summary;
  try {
    summary.stop_reason = trainer.run(observers, interrupt, stop_before_next);
    recorder.finish();
    if (!summary.interrupted() && !job.test.empty()) {
      summary.test = score_test(store, session, problem.case_count(), factory, interrupt);
      if (interrupt.load()) summary.stop_reason = StopReason::interrupted;
    }
  } catch (const LeaseLost&) {
    throw;  // the run is another's now: nothing more is written
  } catch (const std::exception& e) {
    mark_failed(store, recorder, session.run, session.lease, e.what());
    throw;
  }
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.cancelled = summary.interrupted() && keeper.cancel_requested();
  store.set_status(session.run,
                   summary.interrupted() ? RunStatus::interrupted : RunStatus::finished,
                   summary.cancelled ? "cancelled" : enum_name(summary.stop_reason), session.lease);

  summary.run = session.run;
  summary.name = session.name;
  summary.objective = enum_name(job.settings.objective);
  summary.discarded_generation = trainer.discarded_generation();
  summary.store_blocked_seconds = recorder.blocked_seconds();
  summary.writer_seconds = recorder.store_seconds();
  summary.evaluator = evaluator.info;
  const std::vector<GenerationSummary> generations = store.generations(session.run);
  if (!generations.empty()) {
    summary.last_generation = generations.back().gen;
    summary.evaluations = generations.back().evaluations;
    summary.session_evaluations =
        summary.evaluations - (stored.empty() ? 0 : stored.back().evaluations);
    summary.best_initial = store.best_of_generation(session.run, 0, problem.case_count());
    summary.best = store.best_individual(session.run, problem.case_count());
  }
  return summary;
}

Session new_session(RunStore& store, const NewTraining& request) {
  const Job& job = request.job;
  Lease lease = new_lease(request.lease);
  const std::int64_t id = store.create_run(new_run_of(job, request.job_as_given), lease);
  return {id, job.name, job, job.threads, job.backend, std::move(lease), {}};
}

Session resume_session(RunStore& store, const ResumeTraining& request) {
  const RunInfo info = store.find_run(request.run);
  Job job = stored_job(info);
  const int threads = request.threads.value_or(info.threads);
  const Backend backend = request.backend.value_or(job.backend);
  Lease lease = request.held.value_or(new_lease(request.lease));
  // Checked and claimed in one transaction: of two resumes at once, one wins.
  auto claim = [&store, id = info.id, threads, lease](std::size_t restored) {
    store.claim(id, resolved_threads(threads), lease,
                [restored](const RunInfo& run) { check_resumable(run, restored); });
  };
  return {info.id, info.name, std::move(job), threads, backend, std::move(lease), claim};
}

}  // namespace

void check_new_job(const Job& job) {
  job.validate();
  validate_new_run_name(job.name);
  make_problem(job);  // a bad case
}

NewRun new_run_of(const Job& job, const std::string& job_as_given) {
  NewRun run{job.name,
             std::string(enum_name(job.optimizer)),
             std::string(enum_name(job.settings.objective)),
             job.seed,
             job_as_given,
             job_to_json(job).dump(),
             {},
             DEBURR_VERSION,
             resolved_threads(job.threads)};
  run.case_names = case_labels(job.cases);
  return run;
}

TrainingSummary train(const std::string& db_path, const TrainingRequest& request,
                      const EvaluatorFactory& factory, const TrainingHooks& hooks) {
  check_commit_interval(hooks.commit_interval);
  if (const auto* fresh = std::get_if<NewTraining>(&request)) {
    check_new_job(fresh->job);
    fresh->lease.validate();
    Database db(db_path, Database::Access::write);
    RunStore store(db, *hooks.clock);
    return train_session(store, new_session(store, *fresh), factory, hooks);
  }
  std::get<ResumeTraining>(request).lease.validate();
  Database db(db_path, Database::Access::update);
  RunStore store(db, *hooks.clock);
  return train_session(store, resume_session(store, std::get<ResumeTraining>(request)), factory,
                       hooks);
}

}  // namespace deburr
