// deburr evaluate: rule bases × cases, e.g. rules trained on one burr scored
// on the others.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include "api/result_views.hpp"
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "cli/output.hpp"
#include "cli/table1_option.hpp"
#include "core/genes_file.hpp"
#include "core/input_error.hpp"
#include "core/numbers.hpp"
#include "optimizer/job.hpp"
#include "optimizer/workpiece_set.hpp"
#include "service/rule_analysis.hpp"

namespace deburr::cli {

namespace {

struct EvaluateOptions {
  std::vector<std::string> runs;
  std::vector<std::string> genes_files;
  std::vector<std::string> table1;
  std::string cases = "case1,case2,case3";
  std::vector<std::string> assignments;
  std::string db = kDefaultDatabase;
  int threads = 0;
  std::optional<std::string> backend;
  bool json = false;
};

// The cases a --cases list names, its empty pieces ("case1,,case2") left out.
std::vector<std::string> case_names_of(const std::string& list) {
  std::vector<std::string> names;
  for (std::string_view name : split_list(list)) {
    if (!name.empty()) names.emplace_back(name);
  }
  return names;
}

std::vector<RuleSet> rule_rows(const EvaluateOptions& o) {
  Settings defaults;
  for (const std::string& a : o.assignments) apply_assignment(defaults, a);
  std::vector<RuleSet> rows = best_rules_of_runs(o.db, o.runs, o.assignments);
  for (const std::string& file : o.genes_files)
    rows.push_back({file, load_genes_file(file), defaults});
  for (const std::string& entry : o.table1) {
    for (auto& [label, genes] : table1_choice(entry)) rows.push_back({label, genes, defaults});
  }
  if (rows.empty()) throw InputError("name the rules: --run RUN, --genes FILE or --table1 N");
  return rows;
}

// The cases' column headings: a profile's file name rather than its path
// (unless two profiles share the name), so that the table fits a terminal.
std::vector<std::string> case_headings(const std::vector<std::string>& case_names) {
  std::vector<std::string> file_names;
  for (const std::string& name : case_names)
    file_names.push_back(std::filesystem::path(name).filename().string());
  std::vector<std::string> headings;
  for (std::size_t c = 0; c < case_names.size(); ++c) {
    const bool shared = std::count(file_names.begin(), file_names.end(), file_names[c]) > 1;
    headings.push_back(shared ? case_names[c] : file_names[c]);
  }
  return headings;
}

// The table evaluate prints: a row per rule base, a column per case, each
// column as wide as its longest entry (a result takes up to 30 characters).
class ScoreTable {
 public:
  ScoreTable(const std::vector<std::string>& case_names, const std::vector<RuleSet>& rows)
      : case_names_(case_names), headings_(case_headings(case_names)) {
    for (const std::string& heading : headings_)
      widths_.push_back(std::max<std::size_t>(30, heading.size()));
    for (const RuleSet& row : rows) label_width_ = std::max(label_width_, row.label.size());
  }

  std::string header() const {
    std::string line = fmt::format("{:<{}} {:<9}", "rules", label_width_, "objective");
    for (std::size_t c = 0; c < headings_.size(); ++c)
      line += fmt::format(" {:>{}}", headings_[c], widths_[c]);
    return line + fmt::format(" {:>10} {:>10}\n", "mean", "min");
  }

  std::string row(const RuleSet& rules, const RuleScores& scores) const {
    std::string line =
        fmt::format("{:<{}} {:<9}", rules.label, label_width_, enum_name(rules.settings.objective));
    for (std::size_t c = 0; c < scores.results.size(); ++c) {
      const EvaluationResult& r = scores.results[c];
      const std::string cell =
          r.failed() ? fmt::format("0 ({})", enum_name(r.fail_reason))
                     : fmt::format("{:.4f} ({}, {:.3f} mm)", r.score, percent_text(r.removed_frac),
                                   r.max_burr_left * 1e3);
      line += fmt::format(" {:>{}}", cell, widths_[c]);
    }
    return line + fmt::format(" {:>10.4f} {:>10.4f}\n", scores.mean, scores.min);
  }

  // The path of each case its file name heads.
  std::string legend() const {
    std::string text;
    for (std::size_t c = 0; c < headings_.size(); ++c) {
      if (headings_[c] != case_names_[c]) text += headings_[c] + ": " + case_names_[c] + "\n";
    }
    return text;
  }

 private:
  std::vector<std::string> case_names_, headings_;
  std::vector<std::size_t> widths_;
  std::size_t label_width_ = 24;
};

nlohmann::json scores_json(const RuleSet& rules, const RuleScores& scores,
                           const std::vector<std::string>& case_names) {
  return {{"rules", rules.label},
          {"objective", enum_name(rules.settings.objective)},
          {"mean", scores.mean},
          {"min", scores.min},
          {"results", case_results_json(scores.results, case_names)}};
}

int run_evaluate(const EvaluateOptions& o, const EvaluatorFactory& factory) {
  const std::vector<std::string> given = case_names_of(o.cases);
  if (given.empty()) throw InputError("--cases needs at least one case, e.g. --cases case1,case2");
  std::vector<CaseSpec> cases;
  for (const std::string& name : given) {
    if (names_workpiece_set(name)) {
      for (CaseSpec& c : workpiece_set_cases(name, ".")) cases.push_back(std::move(c));
    } else {
      cases.push_back(case_spec(name, "."));
    }
  }
  const std::vector<std::string> case_names = case_labels(cases);
  const std::vector<RuleSet> rows = rule_rows(o);

  nlohmann::json out = nlohmann::json::array();
  const ScoreTable table(case_names, rows);
  if (!o.json) std::cout << table.header();
  for (const RuleSet& row : rows) {
    const RuleScores scores =
        score_rules(row, cases, factory, backend_option(o.backend), o.threads);
    if (o.json) {
      out.push_back(scores_json(row, scores, case_names));
    } else {
      std::cout << table.row(row, scores);
    }
  }
  if (o.json) {
    print_json(out);
    return 0;
  }
  std::cout << table.legend();
  if (std::any_of(rows.begin(), rows.end(), [&](const RuleSet& row) {
        return row.settings.objective != rows.front().settings.objective;
      })) {
    std::cout << "note: the rows are scored under different objectives (a run keeps its own); "
                 "--set objective=NAME scores them all under one\n";
  }
  return 0;
}

}  // namespace

void add_evaluate_command(CLI::App& app, const EvaluatorFactory& factory, int& exit_code) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Score rule bases on several cases: one row per rule base, one column per case with the "
      "score, the burr removed and the max burr left (a failed pass shows its reason).");
  cmd->add_option("--run", o->runs,
                  "The best rules of a run, with the run's settings and objective (repeatable)");
  cmd->add_option("--genes", o->genes_files, "Rules from a file of 34 numbers (repeatable)")
      ->check(file_path());
  cmd->add_option("--table1", o->table1, "Table-1 chromosome N (1-10) or 'all' (repeatable)");
  cmd->add_option("--cases", o->cases,
                  "Comma-separated cases: built-in names, profile CSV paths or workpiece sets "
                  "(a workpieces.toml: each of its workpieces with its own settings)")
      ->capture_default_str();
  cmd->add_option("--set", o->assignments,
                  "Override a setting, also a run's, e.g. --set Ke1=1e5 or --set objective=paper "
                  "(repeatable; the default objective is line)");
  add_db_option(cmd, o->db, "Results database, for --run");
  add_threads_option(cmd, o->threads);
  add_backend_option(cmd, o->backend);
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->callback([o, &factory, &exit_code] { exit_code = run_evaluate(*o, factory); });
}

}  // namespace deburr::cli
