// deburr submit, worker, jobs and cancel: the batch queue in a results
// database, and the workers that train its jobs.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "api/result_views.hpp"
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "cli/logging.hpp"
#include "cli/output.hpp"
#include "core/input_error.hpp"
#include "core/text_file.hpp"
#include "service/batch_queue.hpp"
#include "service/batch_worker.hpp"
#include "service/stop_signals.hpp"

namespace deburr::cli {

namespace {

struct SubmitOptions {
  std::string config;
  std::string db = kDefaultDatabase;
  SubmitOverrides overrides;
};

int run_submit(const SubmitOptions& o) {
  const std::string text = read_text_file(o.config, "job file");
  const std::vector<JobRequest> requests =
      job_requests(text, o.config, std::filesystem::path(o.config).parent_path(), o.overrides);
  const std::vector<std::int64_t> ids = submit_jobs(o.db, requests);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    std::cout << fmt::format("queued job {} ({}) in {}\n", ids[i], requests[i].job.name, o.db);
  }
  return 0;
}

struct WorkerCommandOptions {
  std::string db = kDefaultDatabase;
  WorkerOptions worker;
  std::string log_level = "info";
  bool quiet = false;
};

int run_worker_command(const WorkerCommandOptions& o, const EvaluatorFactory& factory) {
  configure_logging(o.log_level, o.quiet);
  WorkerHooks hooks;
  hooks.on_job_start = [&](const ClaimedJob& job, const StartedRun& run) {
    spdlog::info(
        "job {}: training run {} on {}{}", job.id, run.id, run.evaluator.text(),
        run.continues_after ? fmt::format(", after generation {}", *run.continues_after) : "");
  };
  hooks.on_job_end = [&](const ClaimedJob& job, const JobOutcome& outcome) {
    if (outcome.state == JobState::failed) {
      spdlog::error("job {} failed: {}", job.id, outcome.reason);
      return;
    }
    const TrainingSummary& s = *outcome.summary;
    spdlog::info(
        "job {} {}: run {} after generation {}, best {}", job.id,
        outcome.state == JobState::queued ? "handed back to the queue" : enum_name(outcome.state),
        s.run, s.last_generation ? std::to_string(*s.last_generation) : "-",
        s.best ? fmt::format("{:.6f}", s.best->fitness) : "-");
  };
  // Under MPI, mpirun passes a signal to every rank, and the other ranks cut
  // their passes short: the generation in flight cannot be finished, so it is
  // discarded. On one process, the worker finishes and stores it.
  const bool on_mpi = factory.resolve(Backend::automatic) == Backend::mpi;
  hooks.drain = &StopSignals::stop_requested();
  if (on_mpi) hooks.interrupt = &StopSignals::stop_requested();
  // Said at once: a worker on an empty queue is otherwise silent until a job comes.
  hooks.on_start = [&o] {
    spdlog::info("worker on {}: taking queued jobs{}", o.db,
                 o.worker.once ? " until none is left"
                               : fmt::format(", looking every {} s while none is queued "
                                             "(SIGTERM or Ctrl-C stops it)",
                                             o.worker.poll_seconds));
  };
  StopSignals signals;
  const WorkerSummary summary = run_worker(o.db, o.worker, factory, hooks);
  spdlog::info("worker stops{}: {} job(s) taken", summary.drained ? " (drained)" : "",
               summary.jobs);
  return 0;
}

struct CancelOptions {
  std::int64_t job = 0;
  std::string db = kDefaultDatabase;
};

struct JobsOptions {
  std::string db = kDefaultDatabase;
  bool json = false;
};

int run_jobs(const JobsOptions& o) {
  const std::vector<JobInfo> jobs = list_jobs(o.db);
  if (o.json) {
    print_json(jobs_json(jobs));
    return 0;
  }
  // Names and workers as wide as the longest, so that columns line up.
  std::size_t name_width = 4, worker_width = 6;
  for (const JobInfo& j : jobs) {
    name_width = std::max(name_width, j.name.size());
    worker_width = std::max(worker_width, j.worker.size());
  }
  const std::string row = fmt::format(
      "{{:>4}}  {{:<{}}} {{:<10}} {{:>4}} {{:>4}} {{:>9}} {{:>11}}  {{:<{}}} {{:>9}}  {{}}\n",
      name_width, worker_width);
  print_row(row, "id", "name", "state", "prio", "run", "progress", "best", "worker", "heartbeat",
            "reason");
  for (const JobInfo& j : jobs) {
    const std::string_view state =
        j.state == JobState::running && j.cancel_requested ? "cancelling" : enum_name(j.state);
    // Progress: generations after the initial population (generation 0) of
    // max_generations, so 400/400 when a job of 400 ends (401 stored).
    print_row(row, j.id, j.name, state, j.priority, j.run ? std::to_string(*j.run) : "-",
              fmt::format("{}/{}", std::max(j.generations - 1, 0), j.max_generations),
              j.best ? fmt::format("{:.6f}", *j.best) : "-", j.worker.empty() ? "-" : j.worker,
              j.heartbeat_age ? fmt::format("{:.1f} s", *j.heartbeat_age) : "-", j.reason);
  }
  return 0;
}

}  // namespace

void add_batch_commands(CLI::App& app, const EvaluatorFactory& factory, int& exit_code) {
  auto submit = std::make_shared<SubmitOptions>();
  CLI::App* cmd = app.add_subcommand(
      "submit",
      "Queue training jobs for the workers\n"
      "Queues a job file's job (as train runs it) and prints its id; a [sweep] table in the job "
      "file, or --seeds, queues one job per combination.");
  cmd->add_option("JOB", submit->config, "Job file (TOML); see 'deburr train --print-default-job'")
      ->required()
      ->check(file_path());
  add_db_option(cmd, submit->db, "Results database (SQLite), created if missing");
  cmd->add_option("--name", submit->overrides.name,
                  "Name of the job and its run (default: the job's)");
  cmd->add_option("--priority", submit->overrides.priority,
                  "Higher runs first; among equals, the older")
      ->capture_default_str()
      ->transform(whole_number(-kMaxPriority, kMaxPriority));
  cmd->add_option("--seeds", submit->overrides.seeds, "One job per seed: e.g. 1-20, or 1,4,9-12");
  add_optimizer_option(cmd, submit->overrides.optimizer);
  cmd->add_option("--set", submit->overrides.assignments,
                  "Override a setting after the job file, e.g. --set objective=paper (repeatable)");
  cmd->callback([submit, &exit_code] { exit_code = run_submit(*submit); });

  auto worker = std::make_shared<WorkerCommandOptions>();
  cmd = app.add_subcommand(
      "worker",
      "Train queued jobs: the highest priority, the oldest first, one after another, each under "
      "a lease its heartbeat renews; a job whose worker died is taken over once its lease "
      "expires. SIGTERM/SIGINT drain: the job at hand stops after the generation in flight "
      "(stored), goes back to the queue, and the worker exits 0 (a second signal exits at "
      "once). Under mpirun or srun every rank evaluates.");
  add_db_option(cmd, worker->db);
  cmd->add_option("--threads", worker->worker.threads,
                  "Worker threads, per rank under MPI (default: each job's; 0: OMP_NUM_THREADS, "
                  "else one per core); results do not depend on it")
      ->transform(whole_number(job_key("", "threads")));
  cmd->add_flag("--once", worker->worker.once,
                "Exit when no job is waiting, instead of waiting for more");
  cmd->add_option("--max-jobs", worker->worker.max_jobs, "Exit after this many jobs")
      ->transform(whole_number(1, 1000000000));
  cmd->add_option("--poll", worker->worker.poll_seconds,
                  "Seconds between two looks at an empty queue")
      ->capture_default_str()
      ->check(finite_number(0.001, 3600.0));
  add_lease_options(cmd, worker->worker.lease);
  add_commit_interval_option(cmd, worker->worker.commit_interval);
  add_logging_options(cmd, worker->log_level, worker->quiet);
  cmd->callback(
      [worker, &factory, &exit_code] { exit_code = run_worker_command(*worker, factory); });

  auto jobs = std::make_shared<JobsOptions>();
  cmd = app.add_subcommand("jobs",
                           "List the queued, running (or cancelling) and ended jobs: state, "
                           "priority, run, progress (generations after the initial population, "
                           "of max_generations), best, worker, heartbeat age.");
  add_db_option(cmd, jobs->db);
  cmd->add_flag("--json", jobs->json, "One JSON array");
  cmd->callback([jobs, &exit_code] { exit_code = run_jobs(*jobs); });

  auto cancel = std::make_shared<CancelOptions>();
  cmd = app.add_subcommand("cancel",
                           "Cancel a queued job, or stop a running one\n"
                           "A queued job is cancelled at once, a running one stopped at its next "
                           "generation boundary; its stored generations are kept.");
  cmd->add_option("JOB", cancel->job, "Job id (see 'deburr jobs')")
      ->required()
      ->transform(whole_number(1, 9007199254740991));
  add_db_option(cmd, cancel->db);
  cmd->callback([cancel, &exit_code] {
    const std::int64_t job = cancel->job;
    if (cancel_job(cancel->db, job)) {
      std::cout << fmt::format("job {} cancelled\n", job);
    } else {
      std::cout << fmt::format(
          "job {}: its worker stops it at the next generation boundary after its next heartbeat\n",
          job);
    }
    exit_code = 0;
  });
}

}  // namespace deburr::cli
