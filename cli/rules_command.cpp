// deburr rules: a rule base as a fuzzylite (FLL), MATLAB (FIS), IEC 61131-7
// (FCL) or JSON file, and deburr's own inference at given inputs to check a
// tool that loads it against.
#include <fmt/format.h>

#include <cctype>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "api/rule_files.hpp"
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "cli/settings_options.hpp"
#include "cli/table1_option.hpp"
#include "core/genes_file.hpp"
#include "core/input_error.hpp"
#include "core/text_file.hpp"
#include "service/rule_analysis.hpp"

namespace deburr::cli {

namespace {

struct RulesOptions {
  std::string run;
  std::optional<int> gen;
  std::string table1;
  std::string genes_file;
  std::string format = "fll";
  std::vector<std::string> assignments;
  std::string db = kDefaultDatabase;
  std::string outputs_at;
};

// `text` as an engine name: letters, digits and '_'.
std::string engine_name(const std::string& text) {
  std::string name = "deburr_";
  for (char c : text) {
    const bool word = std::isalnum(static_cast<unsigned char>(c)) != 0;
    if (word) name += c;
    if (!word && name.back() != '_') name += '_';
  }
  while (name.back() == '_') name.pop_back();
  return name;
}

struct ChosenRules {
  std::string engine;  // its engine's name
  Genes genes;
  Settings settings;
};

ChosenRules chosen_rules(const RulesOptions& o) {
  const int given = !o.run.empty() + !o.table1.empty() + !o.genes_file.empty();
  if (given != 1) {
    throw InputError("name one rule base: a run (deburr rules RUN), --table1 N or --genes FILE");
  }
  if (o.gen && o.run.empty()) throw InputError("--gen picks a generation of a run: name the run");
  if (!o.run.empty()) {
    const RuleSet rules = rules_of_run(o.db, o.run, o.gen, o.assignments);
    const std::string gen = o.gen ? fmt::format(" gen {}", *o.gen) : "";
    return {engine_name(rules.label + gen), rules.genes, rules.settings};
  }
  const Settings settings = settings_from_assignments(o.assignments);
  if (!o.genes_file.empty()) {
    return {engine_name(std::filesystem::path(o.genes_file).stem().string()),
            load_genes_file(o.genes_file), settings};
  }
  const std::string one_chromosome =
      fmt::format("--table1 takes one chromosome number here, 1 to 10, not '{}'", o.table1);
  if (o.table1 == "all") throw InputError(one_chromosome);
  std::vector<std::pair<std::string, Genes>> chosen;
  try {
    chosen = table1_choice(o.table1);
  } catch (const InputError&) {
    throw InputError(one_chromosome);
  }
  auto [label, genes] = chosen.front();
  return {engine_name(label), genes, settings};
}

int run_rules(const RulesOptions& o) {
  const RuleFormat format = parse_rule_format(o.format);
  const ChosenRules rules = chosen_rules(o);
  if (!o.outputs_at.empty()) {
    std::cout << rule_outputs_fld(rules.genes, rules.settings,
                                  read_text_file(o.outputs_at, "inputs file"),
                                  fmt::format("inputs file '{}'", o.outputs_at));
    return 0;
  }
  std::cout << rule_file_text(rules.genes, rules.settings, format, rules.engine);
  return 0;
}

}  // namespace

void add_rules_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<RulesOptions>();
  CLI::App* cmd = app.add_subcommand(
      "rules",
      "Write a rule base for other fuzzy-logic tools: fuzzylite (FLL), MATLAB (FIS), PLCs "
      "(IEC 61131-7 FCL) or JSON, by fuzzylite's exporters. Inputs in mm and mm/s, outputs in "
      "table units; 'deburr simulate --rules FILE' reads FLL, FIS and FCL back.");
  cmd->add_option("RUN", o->run, "The run (id or name) whose best rules to write");
  cmd->add_option("--gen", o->gen, "The best of this generation of the run instead")
      ->transform(generation_number());
  cmd->add_option("--table1", o->table1, "Rules: chromosome N (1-10) of the paper's Table 1");
  cmd->add_option("--genes", o->genes_file,
                  "Rules: a file of 34 numbers (whitespace or comma separated, gene order)")
      ->check(file_path());
  auto* format =
      cmd->add_option("--format", o->format, "fll, fis, fcl or json")->capture_default_str();
  cmd->add_option("--set", o->assignments,
                  "Override a setting, e.g. --set softness=0 for crisp rules (over a run's own "
                  "settings; repeatable)");
  add_db_option(cmd, o->db);
  cmd->add_option("--outputs-at", o->outputs_at,
                  "Instead of the file, print deburr's own outputs at the inputs of FILE (rows "
                  "of e1 mm, v2 mm/s, e2 mm), laid out as 'fuzzylite -of fld -dheader true "
                  "-dinputs true' prints the engine's")
      ->check(file_path())
      ->excludes(format);
  cmd->callback([o, &exit_code] { exit_code = run_rules(*o); });
}

}  // namespace deburr::cli
