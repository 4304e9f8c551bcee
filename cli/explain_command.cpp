// deburr explain: the learned rule base as statements a process engineer can
// read, ranked by how much each rule matters.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "api/result_views.hpp"
#include "api/rule_tables.hpp"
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

// Inputs and changes in the units an engineer reads: millimetres for
// positions (and mm/s for the speed), SI otherwise.
struct DisplayUnit {
  double factor;
  std::string_view unit;
};

DisplayUnit input_unit(RuleInput input) {
  return input == RuleInput::v2 ? DisplayUnit{1e3, "mm/s"} : DisplayUnit{1e3, "mm"};
}

DisplayUnit output_unit(const RuleTableLayout& table) {
  return table.si_unit == "m" ? DisplayUnit{1e3, "mm"} : DisplayUnit{1, table.si_unit};
}

std::string adjusted_name(const RuleTableLayout& table) {
  if (table.name == "X1d") return "xd1";
  if (table.name == "X2d") return "xd2";
  return std::string(table.name);
}

std::string rule_label(const RuleInfluence& r) {
  const RuleTableLayout& table = rule_tables()[r.table];
  return r.region < 0 ? fmt::format("{} (all {} rules)", table.name, table.regions)
                      : fmt::format("{} rule {}", table.name, r.region + 1);
}

struct Statement {
  std::string text;
  nlohmann::json json;
};

Statement rule_statement(const RuleBase& rules, const Genes& genes, const Settings& settings, int t,
                         int r) {
  const RuleTableLayout& table = rule_tables()[t];
  const DisplayUnit in = input_unit(table.input), out = output_unit(table);
  const std::string var(enum_name(table.input));
  auto x = [&](double v) { return fmt::format("{:g}", v * in.factor); };
  std::string condition;
  if (r == 0) {
    condition = fmt::format("{} < {} {}", var, x(table.upper(r)), in.unit);
  } else if (r + 1 == table.regions) {
    condition = fmt::format("{} >= {} {}", var, x(table.lower(r)), in.unit);
  } else {
    condition =
        fmt::format("{} in [{}, {}) {}", var, x(table.lower(r)), x(table.upper(r)), in.unit);
  }
  const double consequent = genes[table.first_gene + r];
  const double change = consequent * settings.scales()[t];
  std::string text =
      fmt::format("IF {} THEN {} {}= {:.4g} {} per control step", condition, adjusted_name(table),
                  change < 0 ? "-" : "+", std::abs(change * out.factor), out.unit);
  nlohmann::json edges = nlohmann::json::array();
  std::vector<std::string> edge_text;
  for (int j : {r - 1, r}) {
    if (j < 0 || j + 1 >= table.regions || rules.crisp()) continue;
    const RuleBase::Ramp& ramp = rules.ramp(t, j);
    edges.push_back({ramp.lo, ramp.lo + ramp.span});
    edge_text.push_back(fmt::format("{} to {}", x(ramp.lo), x(ramp.lo + ramp.span)));
  }
  if (!edge_text.empty()) {
    text += fmt::format("  (blends with its neighbours over {} {})", fmt::join(edge_text, " and "),
                        in.unit);
  }
  return {text,
          {{"table", table.name},
           {"rule", r + 1},
           {"input", var},
           {"lower", bound_json(table.lower(r))},
           {"upper", bound_json(table.upper(r))},
           {"blend_intervals", edges},
           {"table_units", consequent},
           {"si", change},
           {"unit", table.si_unit},
           {"statement", text}}};
}

int run_explain(const ExplainOptions& o, const EvaluatorFactory& factory) {
  const Explanation explanation =
      explain_run(o.db, o.run, o.gen, o.shift, factory, backend_option(o.backend), o.threads);
  const RunInfo& run = explanation.run;
  const StoredIndividual& chosen = explanation.chosen;
  const Job& job = explanation.job;
  const InfluenceReport& report = explanation.report;
  const RuleBase rules(job.settings);

  std::vector<Statement> statements;
  for (int t = 0; t < kTableCount; ++t) {
    for (int r = 0; r < rule_tables()[t].regions; ++r) {
      statements.push_back(rule_statement(rules, chosen.genes, job.settings, t, r));
    }
  }
  const BurrRemoval removal = burr_removal(chosen.results);
  if (o.json) {
    nlohmann::json out = {{"run", run.id},
                          {"gen", chosen.gen},
                          {"idx", chosen.idx},
                          {"objective", run.objective},
                          {"fitness", report.fitness},
                          {"removed_frac", removal.removed_frac},
                          {"max_burr_left", removal.max_burr_left},
                          {"shift", o.shift}};
    for (const RuleInfluence& r : report.rules) {
      out["influence"].push_back(
          {{"table", rule_tables()[r.table].name},
           {"rule", r.region < 0 ? nlohmann::json(nullptr) : nlohmann::json(r.region + 1)},
           {"up", r.up},
           {"down", r.down}});
    }
    for (const Statement& s : statements) out["rules"].push_back(s.json);
    print_json(out);
    return 0;
  }
  std::cout << fmt::format(
      "run {} ({}), generation {} individual {}: fitness {:.6f} ({} objective; {}) on {}\n\n",
      run.id, run.name, chosen.gen, chosen.idx, report.fitness, run.objective,
      removal_text(removal), fmt::join(run.case_names, ", "));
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
                           rules.crisp() ? ", crisp" : "");
  for (const Statement& s : statements) std::cout << "  " << s.text << '\n';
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
