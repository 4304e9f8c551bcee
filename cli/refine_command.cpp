// deburr refine and deburr compare: NLopt baselines beside a run's ES, on
// one axis of evaluations spent.
#include <fmt/format.h>
#include <unistd.h>

#include <iostream>
#include <map>
#include <memory>

#include "api/comparison.hpp"
#include "api/result_views.hpp"
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "cli/output.hpp"
#include "cli/progress.hpp"
#include "core/input_error.hpp"
#include "service/refinement_service.hpp"
#include "service/stop_signals.hpp"
#include "storage/run_store.hpp"

namespace deburr::cli {

namespace {

struct RefineOptions {
  std::string run;
  std::string db = kDefaultDatabase;
  std::string from = "best";
  RefineConfig config;
  int threads = 0;
  std::optional<std::string> backend;
  bool json = false;
};

// How a refinement ended, in words rather than NLopt's return code `code`.
std::string ending_text(const std::string& code) {
  if (code == "MAXEVAL_REACHED") return "stopped at its budget (--max-evals)";
  if (code == "FORCED_STOP") return "was interrupted";
  if (code == "SUCCESS" || code == "FTOL_REACHED" || code == "XTOL_REACHED") {
    return "converged: its steps became too small to improve the fitness";
  }
  if (code == "ROUNDOFF_LIMITED") return "stopped: rounding errors kept it from improving";
  return "ended with NLopt's " + code;
}

int run_refine(const RefineOptions& o, const EvaluatorFactory& factory) {
  RefineRequest request{o.run, o.from, o.config, o.threads, backend_option(o.backend)};
  const auto announce = [&](const RefinementSummary& started) {
    if (o.json) return;
    std::cout << fmt::format("refinement {} of run {}: {} from {}, at most {} evaluations\n",
                             started.id, started.run.id, started.config.algorithm, o.from,
                             started.config.max_evals)
              << std::flush;
  };
  // On a terminal, a progress line; in a log, only the outcome.
  std::optional<RefineProgress> progress;
  if (isatty(STDERR_FILENO) == 1) progress.emplace(o.config.max_evals);
  RefinementSummary summary;
  {
    StopSignals signals;
    summary = refine_run(o.db, request, factory, StopSignals::stop_requested(), announce,
                         progress ? &*progress : nullptr);
  }
  if (progress) progress->end_line();
  const RefineResult& result = summary.result;
  if (o.json) {
    const nlohmann::json out = {
        {"refinement", summary.id},
        {"run", summary.run.id},
        {"objective", summary.run.objective},
        {"algorithm", summary.config.algorithm},
        {"return_code", result.return_code},
        {"evaluations", result.evaluations},
        {"start_fitness", result.start_fitness},
        {"best_fitness", result.best_fitness},
        {"genes", summary.best},
        {"results", case_results_json(summary.best_results, summary.run.case_names)}};
    print_json(out);
  } else {
    std::cout << fmt::format(
        "refinement {} {}: fitness {:.6f} -> {:.6f} ({:+.6f}) in {} evaluations; {}\n", summary.id,
        ending_text(result.return_code), result.start_fitness, result.best_fitness,
        result.best_fitness - result.start_fitness, result.evaluations,
        removal_text(burr_removal(summary.best_results)));
  }
  return result.return_code == "FORCED_STOP" ? 130 : 0;
}

struct CompareOptions {
  std::string run;
  std::string db = kDefaultDatabase;
  bool json = false;
  bool csv = false;
};

int run_compare(const CompareOptions& o) {
  if (o.json && o.csv) throw InputError("choose one of --json and --csv");
  Database db(o.db, Database::Access::read);
  RunStore store(db);
  const RunInfo run = store.find_run(o.run);
  const std::vector<ComparedSeries> series = compared_series(store, run);
  if (o.csv) {
    std::cout << "series,evaluations,best_so_far\n";
    for (const ComparedSeries& s : series) {
      for (const auto& [spent, best] : s.points)
        std::cout << fmt::format("{},{},{}\n", csv_field(s.name), spent, best);
    }
    return 0;
  }
  if (o.json) {
    print_json(comparison_json(run, series));
    return 0;
  }
  long longest = 0;
  for (const ComparedSeries& s : series) {
    if (!s.points.empty()) longest = std::max(longest, s.points.back().first);
  }
  std::cout << fmt::format(
      "run {} ({}): best fitness so far ({} objective) against evaluations spent\n", run.id,
      run.name, run.objective);
  std::cout << fmt::format("{:>11}", "evaluations");
  for (std::size_t i = 0; i < series.size(); ++i)
    std::cout << fmt::format(" {:>12}", i == 0 ? series[0].name : "#" + std::to_string(i));
  std::cout << '\n';
  std::vector<long> marks;
  for (long m = 10; m < longest; m *= 10) {
    for (long f : {1, 2, 5}) {
      if (f * m < longest) marks.push_back(f * m);
    }
  }
  marks.push_back(longest);
  for (long m : marks) {
    std::cout << fmt::format("{:>11}", m);
    for (const ComparedSeries& s : series) {
      std::optional<double> b = best_at(s, m);
      std::cout << fmt::format(" {:>12}", b ? fmt::format("{:.6f}", *b) : "-");
    }
    std::cout << '\n';
  }
  for (std::size_t i = 1; i < series.size(); ++i)
    std::cout << fmt::format("#{}: {}\n", i, series[i].name);
  return 0;
}

}  // namespace

void add_refine_commands(CLI::App& app, const EvaluatorFactory& factory, int& exit_code) {
  auto o = std::make_shared<RefineOptions>();
  std::string algorithms;
  for (std::string_view name : refine_algorithms())
    algorithms += (algorithms.empty() ? "" : ", ") + std::string(name);
  CLI::App* refine_cmd = app.add_subcommand(
      "refine",
      "Refine a run's chromosome with NLopt, a baseline beside training\n"
      "NLopt maximises the run's fitness within the gene bounds; every evaluation's "
      "best-so-far is stored with the run ('deburr compare' shows it).");
  refine_cmd->add_option("RUN", o->run, "Run id or name")->required();
  add_db_option(refine_cmd, o->db);
  refine_cmd
      ->add_option("--from", o->from,
                   "Start: best (of the run), initial (best of generation 0) or a genes file")
      ->capture_default_str()
      ->check(file_path());
  refine_cmd->add_option("--algorithm", o->config.algorithm, "One of " + algorithms)
      ->capture_default_str();
  refine_cmd->add_option("--max-evals", o->config.max_evals, "Evaluation budget")
      ->transform(whole_number(1, 10000000))
      ->capture_default_str();
  refine_cmd
      ->add_option("--step", o->config.step, "Initial step of the local algorithms [table units]")
      ->capture_default_str()
      ->check(finite_number());
  refine_cmd->add_option("--seed", o->config.seed, "Seed of the stochastic global algorithms")
      ->transform(whole_number(job_key("", "seed")))
      ->capture_default_str();
  add_threads_option(refine_cmd, o->threads);
  add_backend_option(refine_cmd, o->backend);
  refine_cmd->add_flag("--json", o->json,
                       "Print the outcome as one JSON object: fitness, best genes, its results");
  refine_cmd->callback([o, &factory, &exit_code] { exit_code = run_refine(*o, factory); });

  auto c = std::make_shared<CompareOptions>();
  CLI::App* compare_cmd = app.add_subcommand(
      "compare",
      "Compare a run's optimizer and its refinements\n"
      "The run's optimizer and each of its refinements on one axis: evaluations spent "
      "against the best fitness so far.");
  compare_cmd->add_option("RUN", c->run, "Run id or name")->required();
  add_db_option(compare_cmd, c->db);
  compare_cmd->add_flag("--json", c->json, "Every point as JSON");
  compare_cmd->add_flag("--csv", c->csv, "Every point as CSV: series,evaluations,best_so_far");
  compare_cmd->callback([c, &exit_code] { exit_code = run_compare(*c); });
}

}  // namespace deburr::cli
