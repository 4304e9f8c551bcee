// deburr simulate: one deburring pass of chosen rules on one case.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>

#include "api/result_views.hpp"
#include "api/rule_files.hpp"
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "cli/output.hpp"
#include "cli/settings_options.hpp"
#include "cli/table1_option.hpp"
#include "core/burr_case.hpp"
#include "core/genes_file.hpp"
#include "core/input_error.hpp"
#include "core/model.hpp"
#include "core/numbers.hpp"
#include "core/simulator.hpp"

namespace deburr::cli {

namespace {

struct SimulateOptions {
  std::string case_name = "case1";
  std::string profile;
  std::string table1 = "1";
  std::string genes_file;
  std::string rules_file;
  std::vector<std::string> assignments;
  std::string trace_file;
  std::string surface_file;
  bool json = false;
};

struct Candidate {
  std::string label;  // "table1 3" or the genes file
  Genes genes;
};

std::vector<Candidate> chosen_rules(const SimulateOptions& options) {
  if (!options.genes_file.empty())
    return {{options.genes_file, load_genes_file(options.genes_file)}};
  std::vector<Candidate> candidates;
  for (auto& [label, genes] : table1_choice(options.table1)) candidates.push_back({label, genes});
  return candidates;
}

// `settings` with what rules file `file` fixes: its softness (which its
// ramps have) and the scales it states, unless --set gives them; a --set
// scale that contradicts the file is refused. A scale neither the file nor
// --set gives is the settings' own, which a warning says in one line.
void adopt_rule_file(Settings& settings, const EngineRules& file, const SimulateOptions& options) {
  settings.softness = file.softness;
  std::vector<std::string> unknown;
  for (int t = 0; t < kTableCount; ++t) {
    const std::string name = fmt::format("scale_{}", rule_tables()[t].name);
    if (!file.scales[t]) {
      if (!assigns(options.assignments, name)) unknown.push_back(name);
      continue;
    }
    if (!assigns(options.assignments, name)) {
      apply_setting(settings, name, format_number(*file.scales[t]));
    } else if (settings.scales()[t] != *file.scales[t]) {
      throw InputError(fmt::format(
          "--set {}={} contradicts rules file '{}', whose {} outputs are in units of {} {}: "
          "drop the --set, or write the rules again with it",
          name, format_number(settings.scales()[t]), options.rules_file, rule_tables()[t].name,
          format_number(*file.scales[t]), rule_tables()[t].si_unit));
    }
  }
  if (!unknown.empty()) {
    std::cerr << fmt::format(
        "deburr: warning: rules file '{}' does not state {}: the settings' values apply, and "
        "rules trained with others score differently here (give them with --set {}=...)\n",
        options.rules_file, fmt::join(unknown, ", "), unknown.front());
  }
}

int run_simulate(const SimulateOptions& options) {
  Settings settings = settings_from_assignments(options.assignments);
  std::optional<EngineRules> file;
  if (!options.rules_file.empty()) {
    const bool softness_given = assigns(options.assignments, "softness");
    file = load_rule_file(options.rules_file,
                          softness_given ? std::optional(settings.softness) : std::nullopt);
    adopt_rule_file(settings, *file, options);
  }
  const Model model(settings);
  const Case c = options.profile.empty() ? make_builtin_case(options.case_name, settings)
                                         : load_profile_case(options.profile, settings);
  const std::vector<Candidate> candidates =
      file ? std::vector<Candidate>{{options.rules_file, file->genes}} : chosen_rules(options);
  const bool want_trace = !options.trace_file.empty();
  if (candidates.size() > 1 && (want_trace || !options.surface_file.empty())) {
    throw InputError("--trace and --surface write one pass: choose one chromosome with --table1 N");
  }
  // Both checked before the pass, and before either is written.
  std::optional<OutputFile> trace_file, surface_file;
  if (want_trace) trace_file.emplace(options.trace_file, "--trace");
  if (!options.surface_file.empty()) surface_file.emplace(options.surface_file, "--surface");

  Workspace workspace;
  Trace trace;
  std::vector<EvaluationResult> results;
  for (const Candidate& candidate : candidates) {
    results.push_back(
        evaluate(model, candidate.genes, c, workspace, want_trace ? &trace : nullptr));
  }
  if (trace_file) write_trace_csv(*trace_file, trace);
  if (surface_file) write_surface_csv(*surface_file, model.grid(), c.surface, workspace.surface());

  if (options.json) {
    nlohmann::json out;
    if (candidates.size() == 1) {
      out = result_json(results.front());
      out["rules"] = candidates.front().label;
    } else {
      for (std::size_t i = 0; i < results.size(); ++i) {
        nlohmann::json entry = result_json(results[i]);
        entry["rules"] = candidates[i].label;
        out["results"].push_back(entry);
      }
    }
    out["objective"] = enum_name(settings.objective);
    out["case"] = c.name;
    print_json(out);
  } else if (candidates.size() == 1) {
    std::cout << fmt::format("{} on {} (softness {}):\n", candidates.front().label, c.name,
                             settings.softness)
              << result_summary(results.front(), settings.objective, settings.Tc);
  } else {
    std::cout << fmt::format("Table-1 chromosomes on {} (softness {}, {} objective):\n", c.name,
                             settings.softness, enum_name(settings.objective))
              << result_table_header("rules") << '\n';
    for (std::size_t i = 0; i < results.size(); ++i) {
      std::cout << result_table_row(candidates[i].label, results[i]) << '\n';
    }
    std::cout << result_table_legend();
  }
  return 0;
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Simulate one deburring pass of a rule base on a case and score it.");
  auto* case_option = cmd->add_option("--case", options->case_name,
                                      "Built-in case: case1, case2 or case3 (1, 2, 3 mm burr)")
                          ->capture_default_str();
  cmd->add_option("--profile", options->profile,
                  "Measured burr profile: CSV of x2,h pairs in metres, x2 increasing")
      ->check(file_path())
      ->excludes(case_option);
  auto* table1_option =
      cmd->add_option("--table1", options->table1,
                      "Rules: chromosome N (1-10) of the paper's Table 1, or 'all' for a table")
          ->capture_default_str();
  auto* genes_option =
      cmd->add_option("--genes", options->genes_file,
                      "Rules: a file of 34 numbers (whitespace or comma separated, gene order)")
          ->check(file_path())
          ->excludes(table1_option);
  cmd->add_option("--rules", options->rules_file,
                  "Rules: an FLL, FIS or FCL file as 'deburr rules' writes it (its softness "
                  "applies)")
      ->check(file_path())
      ->excludes(table1_option)
      ->excludes(genes_option);
  cmd->add_option(
      "--set", options->assignments,
      "Override a setting, e.g. --set kb=2e-4 or --set objective=paper (the default objective "
      "is line; repeatable; 'deburr settings' lists them)");
  cmd->add_option("--trace", options->trace_file,
                  "Write one CSV row per control instant (t, x, v, xd, M, B, K, F, surface)")
      ->check(file_path());
  cmd->add_option("--surface", options->surface_file,
                  "Write the surface (x2, initial and final height) as CSV")
      ->check(file_path());
  cmd->add_flag("--json", options->json, "Print the result as one JSON object");
  cmd->callback([options, &exit_code] { exit_code = run_simulate(*options); });
}

}  // namespace deburr::cli
