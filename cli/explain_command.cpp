// deburr explain: the learned rule base as statements a process engineer can
// read, ranked by how much each rule matters.
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "api/result_views.hpp"
#include "api/rule_statements.hpp"
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "cli/output.hpp"
#include "core/rule_base.hpp"
#include "service/rule_analysis.hpp"

namespace deburr::cli {

namespace {

struct ExplainOptions {
  std::string run;
  std::string db = kDefaultDatabase;
  std::optional<int> gen;
  double shift = 3;
  int threads = 0;
  std::optional<std::string> backend;
  bool json = false;
};

std::string rule_label(const RuleInfluence& r) {
  const RuleTableLayout& table = rule_tables()[r.table];
  return r.region < 0 ? fmt::format("{} (all {} rules)", table.name, table.regions)
                      : fmt::format("{} rule {}", table.name, r.region + 1);
}

int run_explain(const ExplainOptions& o, const EvaluatorFactory& factory) {
  const Explanation explanation =
      explain_run(o.db, o.run, o.gen, o.shift, factory, backend_option(o.backend), o.threads);
  const RunInfo& run = explanation.run;
  const StoredIndividual& chosen = explanation.chosen;
  const Job& job = explanation.job;
  const InfluenceReport& report = explanation.report;
  if (o.json) {
    print_json(explanation_json(explanation, o.shift));
    return 0;
  }
  std::cout << fmt::format(
      "run {} ({}), generation {} individual {}: fitness {:.6f} ({} objective; {}) on {}\n\n",
      run.id, run.name, chosen.gen, chosen.idx, report.fitness, run.objective,
      removal_text(burr_removal(chosen.results)), fmt::join(case_labels(job.cases), ", "));
  std::cout << fmt::format(
      "Influence: fitness change when a rule's consequents move by ±{:g} table units\n", o.shift);
  std::cout << fmt::format("  {:>4}  {:<20} {:>11} {:>11}\n", "rank", "rule", "+", "-");
  int rank = 1;
  for (const RuleInfluence& r : report.rules) {
    std::cout << fmt::format("  {:>4}  {:<20} {:>+11.5f} {:>+11.5f}\n", rank++, rule_label(r), r.up,
                             r.down);
  }
  std::cout << fmt::format(
      "  A change of {:+.5f}, minus the fitness, means the pass then fails and scores 0.\n"
      "  X1d and X2d are the tables of the commanded point: xd1 and xd2 below.\n",
      -report.fitness);
  std::cout << fmt::format("\nThe rules (softness {:g}){}:\n", job.settings.softness,
                           RuleBase(job.settings).crisp() ? ", crisp" : "");
  for (const RuleStatement& s : rule_statements(chosen.genes, job.settings)) {
    std::cout << "  " << s.text << '\n';
  }
  return 0;
}

}  // namespace

void add_explain_command(CLI::App& app, const EvaluatorFactory& factory, int& exit_code) {
  auto o = std::make_shared<ExplainOptions>();
  CLI::App* cmd =
      app.add_subcommand("explain",
                         "Explain a run's best rules as statements ranked by influence\n"
                         "The rules read as IF-THEN statements, ranked by the fitness change when "
                         "each rule (and each whole table) moves by ±shift.");
  cmd->add_option("RUN", o->run, "Run id or name")->required();
  add_db_option(cmd, o->db);
  cmd->add_option("--gen", o->gen, "Explain the best of this generation (default: of the run)")
      ->transform(generation_number());
  cmd->add_option("--shift", o->shift, "Perturbation [table units]")
      ->capture_default_str()
      ->check(finite_number());
  add_threads_option(cmd, o->threads);
  add_backend_option(cmd, o->backend);
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->callback([o, &factory, &exit_code] { exit_code = run_explain(*o, factory); });
}

}  // namespace deburr::cli
