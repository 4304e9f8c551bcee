// deburr train and deburr resume: long-running, resumable training runs.
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "cli/logging.hpp"
#include "cli/output.hpp"
#include "cli/progress.hpp"
#include "core/input_error.hpp"
#include "core/text_file.hpp"
#include "optimizer/job.hpp"
#include "service/held_out_scoring.hpp"
#include "service/run_lookup.hpp"
#include "service/stop_signals.hpp"
#include "service/training_service.hpp"

namespace deburr::cli {

namespace {

struct TrainOptions {
  std::string config;
  std::string db = kDefaultDatabase;
  std::optional<int> threads;
  std::optional<std::string> backend;
  std::optional<std::string> name;
  std::optional<std::uint64_t> seed;
  std::optional<OptimizerKind> optimizer;
  std::optional<int> generations;
  std::optional<int> population;
  std::vector<std::string> assignments;  // --set name=value
  LeaseTerms lease;
  double commit_interval = kDefaultCommitInterval;
  std::string log_level = "info";
  bool quiet = false;
  bool print_default_job = false;
};

// The job as the user gave it: the job file's text `given` and the flags
// that override it.
std::string job_as_given(const TrainOptions& o, std::string given) {
  std::string flags;
  if (o.threads) flags += fmt::format(" --threads {}", *o.threads);
  if (o.backend) flags += fmt::format(" --backend {}", *o.backend);
  if (o.name) flags += fmt::format(" --name '{}'", *o.name);
  if (o.seed) flags += fmt::format(" --seed {}", *o.seed);
  if (o.optimizer) flags += fmt::format(" --optimizer {}", enum_name(*o.optimizer));
  if (o.generations) flags += fmt::format(" --generations {}", *o.generations);
  if (o.population) flags += fmt::format(" --population {}", *o.population);
  for (const std::string& assignment : o.assignments) flags += " --set " + assignment;
  if (!flags.empty()) given += "# command-line overrides:" + flags + "\n";
  return given;
}

// The held-out summary of the run's selected rules, read back from the file
// as `deburr best` shows it; none for a run without held-out results. Read
// in a transaction of a connection that may write, as training's last one
// did: closing it then folds the log into the file and removes the -wal and
// -shm files, which a read-only connection would leave beside it.
std::optional<HeldOutSummary> stored_held_out(const TrainingSummary& s, const std::string& db) {
  Database database(db, Database::Access::update_checked);
  RunStore store(database);
  std::optional<HeldOutSummary> summary;
  database.transaction(
      [&] { summary = held_out_summary(store, store.find_run(std::to_string(s.run)), *s.best); });
  return summary;
}

void print_summary(const TrainingSummary& s, const std::string& db) {
  if (s.discarded_generation) {
    std::cerr << fmt::format(
        "deburr: generation {} was cut short by the interrupt and discarded; resume evaluates it "
        "again\n",
        *s.discarded_generation);
  }
  if (!s.last_generation) {  // interrupted before the first generation
    std::cerr << fmt::format(
        "deburr: interrupted before generation 0; start it again with: "
        "deburr resume {} --db {}\n",
        s.run, db);
    return;
  }
  // A resumed run's evaluations are partly an earlier session's: the time
  // is only this session's.
  const std::string evaluations =
      s.session_evaluations == s.evaluations
          ? fmt::format("{} evaluations in {:.2f} s", s.evaluations, s.wall_seconds)
          : fmt::format("{} evaluations, {} of them in this session's {:.2f} s", s.evaluations,
                        s.session_evaluations, s.wall_seconds);
  std::cout << fmt::format(
      "run {} {} after generation {} ({}): {} on {}; storing held training up {:.4f} s "
      "({:.2f}%), the writer thread took {:.3f} s\n",
      s.run, s.interrupted() ? "interrupted" : "finished", *s.last_generation,
      enum_name(s.stop_reason), evaluations, s.evaluator.text(), s.store_blocked_seconds,
      100 * s.storage_share(), s.writer_seconds);
  std::cout << fmt::format("  {:<26} {:>12} {:>13} {:>14}\n", "", "score (" + s.objective + ")",
                           "burr removed", "max burr left");
  auto row = [&](const std::string& label, double fitness,
                 std::span<const EvaluationResult> results, const std::string& feasibility) {
    const BurrRemoval removal = burr_removal(results);
    std::cout << fmt::format("  {:<26} {:>12.6f} {:>13} {:>11.4f} mm{}\n", label, fitness,
                             percent_text(removal.removed_frac), removal.max_burr_left * 1e3,
                             feasibility);
  };
  row("best initial chromosome", s.best_initial->fitness, s.best_initial->results,
      feasibility_text(s.best_initial->violation));
  row(fmt::format("trained rules (gen {})", s.best->gen), s.best->fitness, s.best->results,
      feasibility_text(s.best->violation));
  if (const std::optional<HeldOutSummary> held_out = stored_held_out(s, db)) {
    std::cout << held_out_text(*held_out);
  }
  if (s.interrupted()) {
    std::cerr << fmt::format("deburr: interrupted; continue with: deburr resume {} --db {}\n",
                             s.run, db);
  }
}

// Trains as `request` says, committing at most every `commit_interval`
// seconds, printing the run's id when it starts, a progress line (unless
// quiet) and the summary; returns the exit status (0 done, 130 interrupted).
int train_and_report(const TrainingRequest& request, const std::string& db_path,
                     double commit_interval, bool quiet, const EvaluatorFactory& factory) {
  ProgressLine progress(isatty(STDERR_FILENO) == 1);
  TrainingHooks hooks;
  std::optional<std::int64_t> run;
  hooks.on_start = [&](const StartedRun& started) {
    run = started.id;
    progress.set_last_generation(started.job->stop.max_generations);
    std::cout << fmt::format("run {} ({}) in {}\n", started.id, started.name, db_path)
              << std::flush;
  };
  if (!quiet) hooks.observers.push_back(&progress);
  hooks.interrupt = &StopSignals::stop_requested();
  hooks.commit_interval = commit_interval;
  TrainingSummary summary;
  try {
    StopSignals signals;
    summary = train(db_path, request, factory, hooks);
  } catch (const RankLost& e) {
    if (!run) throw;
    progress.end_line();
    throw RankLost(fmt::format("{}; run {} keeps its stored generations: deburr resume {} --db {}",
                               e.what(), *run, *run, db_path));
  }
  progress.end_line();
  print_summary(summary, db_path);
  return summary.interrupted() ? 130 : 0;
}

int run_train(const TrainOptions& o, const EvaluatorFactory& factory) {
  if (o.print_default_job) {
    Job job;
    for (const std::string& assignment : o.assignments) apply_assignment(job.settings, assignment);
    job.validate();
    std::cout << job_toml(job);
    return 0;
  }
  configure_logging(o.log_level, o.quiet);
  // Read once: a pipe (--config <(...)) gives its text only once.
  const std::string given = o.config.empty() ? "" : read_text_file(o.config, "job file");
  Job job = o.config.empty()
                ? Job{}
                : parse_job_toml(given, o.config, std::filesystem::path(o.config).parent_path());
  if (o.threads) job.threads = *o.threads;
  if (o.backend) job.backend = *parse_enum<Backend>(*o.backend);
  if (o.name) job.name = *o.name;
  if (o.seed) job.seed = *o.seed;
  if (o.optimizer) job.optimizer = *o.optimizer;
  if (o.generations) job.stop.max_generations = *o.generations;
  if (o.population)
    (job.optimizer == OptimizerKind::cmaes ? job.cmaes.lambda : job.es.population) = *o.population;
  for (const std::string& assignment : o.assignments) apply_assignment(job.settings, assignment);
  return train_and_report(NewTraining{job, job_as_given(o, given), o.lease}, o.db,
                          o.commit_interval, o.quiet, factory);
}

struct ResumeOptions {
  std::string run;
  std::string db = kDefaultDatabase;
  std::optional<int> threads;
  std::optional<std::string> backend;
  LeaseTerms lease;
  double commit_interval = kDefaultCommitInterval;
  std::string log_level = "info";
  bool quiet = false;
};

int run_resume(const ResumeOptions& o, const EvaluatorFactory& factory) {
  configure_logging(o.log_level, o.quiet);
  ResumeTraining request{o.run, o.threads, std::nullopt, o.lease, std::nullopt};
  if (o.backend) request.backend = *parse_enum<Backend>(*o.backend);
  return train_and_report(request, o.db, o.commit_interval, o.quiet, factory);
}

struct ValidateOptions {
  std::string run;
  std::string db = kDefaultDatabase;
  int threads = 0;
};

int run_validate(const ValidateOptions& o) {
  const HeldOutReport report = validate_run(o.db, o.run, o.threads);
  std::cout << fmt::format("run {} ({}): scored again on its held-out sets\n", report.run.id,
                           report.run.name)
            << held_out_text(summarise_held_out(stored_job(report.run), report.selected,
                                                report.validation, report.test.score));
  return 0;
}

}  // namespace

void add_validate_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Score a run's selected rules on its test set again\n"
      "The selected rules: the best on the validation set if the job has one, else the best. "
      "The test scores replace those stored (the same numbers); the validation set's are "
      "printed beside them.");
  cmd->add_option("RUN", o->run, "Run id or name (the newest run of that name)")->required();
  add_db_option(cmd, o->db);
  cmd->add_option("--threads", o->threads,
                  "Worker threads (0: OMP_NUM_THREADS, else one per core); results do not "
                  "depend on it")
      ->transform(whole_number(job_key("", "threads")));
  cmd->callback([o, &exit_code] { exit_code = run_validate(*o); });
}

void add_train_command(CLI::App& app, const EvaluatorFactory& factory, int& exit_code) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand(
      "train",
      fmt::format(
          "Train rules (the paper's ES or CMA-ES), storing every generation\n"
          "Without --config: the paper's job (case1, the ten Table-1 chromosomes, 100 "
          "generations) scored by the line objective (--set objective=paper for the paper's "
          "score). On a terminal a progress line shows each generation; in a log, the first, one "
          "every {} s and the last (every one with --log-level debug). SIGINT/SIGTERM stop within "
          "the passes in flight (four per thread, run side by side), discarding the generation in "
          "flight, and exit with status 130 (a second signal exits at once); 'deburr resume' "
          "continues. Under mpirun or srun every rank evaluates and rank 0 stores and prints "
          "(docs/SCALING.md).",
          ProgressLine::kLogInterval.count()));
  cmd->add_option("--config", o->config, "Job file (TOML); see --print-default-job")
      ->check(file_path());
  add_db_option(cmd, o->db, "Results database (SQLite), created if missing");
  cmd->add_option("--threads", o->threads,
                  "Worker threads, per rank under MPI (0: OMP_NUM_THREADS, else one per core the "
                  "process may "
                  "use); results do not depend on it")
      ->transform(whole_number(job_key("", "threads")));
  add_backend_option(cmd, o->backend, "the job's, auto");
  cmd->add_option("--name", o->name, "Name of the run");
  cmd->add_option("--seed", o->seed, "Random seed (default: the job's, 1)")
      ->transform(whole_number(job_key("", "seed")));
  add_optimizer_option(cmd, o->optimizer);
  cmd->add_option("--generations", o->generations, "Reproduction rounds (stop.max_generations)")
      ->transform(whole_number(job_key("stop", "max_generations")));
  cmd->add_option("--population", o->population,
                  "Individuals per generation (es.population, or cmaes.population for CMA-ES)")
      ->transform(whole_number(job_key("es", "population")));
  cmd->add_option("--set", o->assignments,
                  "Override a setting after the job file, e.g. --set objective=paper (repeatable; "
                  "'deburr settings' lists them)");
  add_lease_options(cmd, o->lease);
  add_commit_interval_option(cmd, o->commit_interval);
  add_logging_options(cmd, o->log_level, o->quiet);
  cmd->add_flag("--print-default-job", o->print_default_job,
                "Print a complete, commented job file with every default (and any --set "
                "applied), and exit");
  cmd->callback([o, &factory, &exit_code] { exit_code = run_train(*o, factory); });
}

void add_resume_command(CLI::App& app, const EvaluatorFactory& factory, int& exit_code) {
  auto o = std::make_shared<ResumeOptions>();
  CLI::App* cmd = app.add_subcommand("resume",
                                     "Continue an interrupted run from its last stored generation\n"
                                     "The run ends exactly as if it had never stopped. A run still "
                                     "held by a live lease (its process trains it, or was "
                                     "killed less than its lease timeout ago) is refused.");
  cmd->add_option("RUN", o->run, "Run id or name (the newest run of that name)")->required();
  add_db_option(cmd, o->db);
  cmd->add_option("--threads", o->threads,
                  "Worker threads, per rank under MPI (default: as the run had)")
      ->transform(whole_number(job_key("", "threads")));
  add_backend_option(cmd, o->backend, "the run's job's");
  add_lease_options(cmd, o->lease);
  add_commit_interval_option(cmd, o->commit_interval);
  add_logging_options(cmd, o->log_level, o->quiet);
  cmd->callback([o, &factory, &exit_code] { exit_code = run_resume(*o, factory); });
}

}  // namespace deburr::cli
