// deburr workpieces: draws a seeded set of workpieces, or takes a set a
// stored run used, and writes it out as profile CSV files and a manifest a
// job can name.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "cli/settings_options.hpp"
#include "core/input_error.hpp"
#include "optimizer/workpiece_generator.hpp"
#include "optimizer/workpiece_set.hpp"
#include "service/run_lookup.hpp"
#include "storage/run_store.hpp"

namespace deburr::cli {

namespace {

struct WorkpiecesOptions {
  std::uint64_t seed = 1;
  std::optional<int> count;
  std::string out;
  std::string config;
  std::vector<std::string> assignments;  // --set name=value
  bool force = false;
  bool print_default_config = false;
  // A stored run's set in place of a drawn one: the run, and which of its sets.
  std::string run;
  std::string db = kDefaultDatabase;
  std::optional<int> generation;
  bool validation = false;
  bool test = false;
};

// Throws for a --set of a setting each workpiece draws for itself: it would
// change nothing.
void refuse_drawn_settings(const std::vector<std::string>& assignments) {
  for (const SettingField* field : per_workpiece_fields()) {
    if (assigns(assignments, field->name)) {
      throw InputError(fmt::format(
          "--set {}: every workpiece draws its own {} from generator.{}; give that range in "
          "--config FILE (see --print-default-config)",
          field->name, field->name, field->name));
    }
  }
}

// "ramp 9, step 10, ...": how many of each family `specs` hold, in the
// families' order.
std::string family_counts(const std::vector<WorkpieceSpec>& specs) {
  std::string text;
  for (std::string_view family : enum_name_list<Family>()) {
    const auto n = std::count_if(specs.begin(), specs.end(),
                                 [&](const WorkpieceSpec& s) { return s.family == family; });
    if (n > 0) text += fmt::format("{}{} {}", text.empty() ? "" : ", ", family, n);
  }
  return text;
}

// The set of the stored run o.run that the options name.
RunCases run_cases(const WorkpiecesOptions& o) {
  Database db(o.db, Database::Access::read);
  RunStore store(db);
  const RunInfo run = store.find_run(o.run);
  if (o.validation) return held_out_cases_of(run, HeldOutSet::validation);
  if (o.test) return held_out_cases_of(run, HeldOutSet::test);
  return training_cases_of(run, o.generation.value_or(0));
}

// Writes the set of a stored run the options name.
int write_run_set(const WorkpiecesOptions& o) {
  if (o.out.empty()) throw InputError("deburr workpieces --run RUN needs --out DIR");
  const RunCases set = run_cases(o);
  std::vector<WorkpieceSpec> specs;
  try {
    specs = workpieces_of_cases(set.cases);
  } catch (const InputError& e) {
    throw InputError(set.description + ": " + e.what());
  }
  write_workpiece_set(o.out, specs,
                      set.description +
                          ", each workpiece scoring under the run's settings as in "
                          "the run",
                      o.force ? Overwrite::replace : Overwrite::refuse);
  std::cout << fmt::format("wrote {}, {} workpiece{}, to {}\n", set.description, specs.size(),
                           specs.size() == 1 ? "" : "s",
                           (std::filesystem::path(o.out) / kManifestName).string());
  return 0;
}

int run_workpieces(const WorkpiecesOptions& o) {
  if (!o.run.empty()) return write_run_set(o);
  refuse_drawn_settings(o.assignments);
  const Settings settings = settings_from_assignments(o.assignments);
  if (o.print_default_config) {
    std::cout << generator_toml();
    return 0;
  }
  if (!o.count || o.out.empty()) {
    throw InputError("deburr workpieces needs --count N and --out DIR (or --print-default-config)");
  }
  const GeneratorConfig config =
      o.config.empty() ? GeneratorConfig{} : load_generator_config(o.config);
  const std::vector<WorkpieceSpec> specs = generate_workpieces(config, o.seed, *o.count, settings);
  write_workpiece_set(o.out, specs, {o.seed, config, settings},
                      o.force ? Overwrite::replace : Overwrite::refuse);
  std::cout << fmt::format("wrote {} workpieces (families: {}) to {}\n", specs.size(),
                           family_counts(specs),
                           (std::filesystem::path(o.out) / kManifestName).string());
  return 0;
}

// --run and the options that choose one of its sets, which exclude
// `drawing`, the options of a drawn set.
void add_run_set_options(CLI::App* cmd, WorkpiecesOptions& o,
                         const std::vector<CLI::Option*>& drawing) {
  CLI::Option* run =
      cmd->add_option("--run", o.run,
                      "Write a set this stored run (an id or a name) was scored on, in place of "
                      "drawing one: generation 0's training set unless told otherwise");
  for (CLI::Option* option : drawing) run->excludes(option);
  add_db_option(cmd, o.db, "Results database, for --run");
  CLI::Option* generation =
      cmd->add_option("--generation", o.generation,
                      "With --run: the training set generation G was scored on, the set of G's "
                      "epoch when the run resamples (default: 0)")
          ->transform(generation_number())
          ->needs(run);
  CLI::Option* validation =
      cmd->add_flag("--validation", o.validation, "With --run: the run's validation set")
          ->needs(run)
          ->excludes(generation);
  cmd->add_flag("--test", o.test, "With --run: the run's test set")
      ->needs(run)
      ->excludes(generation)
      ->excludes(validation);
}

}  // namespace

void add_workpieces_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<WorkpiecesOptions>();
  CLI::App* cmd = app.add_subcommand(
      "workpieces",
      "Write a drawn or a run's workpiece set as profiles and a manifest\n"
      "Each workpiece is a burr profile of one family (ramp, step, spike, gap, sawtooth, rough, "
      "multi) with its own process settings (Be1, Be2, Ke1, Ke2, C_fri, kb, sigma, x1_init), "
      "drawn from the seed alone: the same seed gives the same set, and workpiece i the same "
      "whatever --count is. Writes DIR/<name>.csv for each and DIR/workpieces.toml, which names "
      "them with their settings, the seed and the generator configuration; a job file can name "
      "it. docs/MODEL.md gives each family's distributions.\n"
      "With --run, writes a set the run was scored on in place of drawing one: the training set "
      "of a generation (its epoch's under resample), or the validation or test set. Each of its "
      "cases is written as a workpiece with its profile and its own settings, named after the "
      "case (seed11/e1/w0003-spike as seed11-e1-w0003-spike); under the run's settings they "
      "score as in the run, bit for bit (deburr evaluate --run RUN --cases DIR/workpieces.toml). "
      "A set holding a built-in case (case1, case2, case3) is refused: a manifest lists "
      "profiles, and the built-in case is named as itself beside the set.");
  CLI::Option* seed = cmd->add_option("--seed", o->seed, "Random seed")
                          ->capture_default_str()
                          ->transform(whole_number(job_key("", "seed")));
  CLI::Option* count = cmd->add_option("--count", o->count, "How many workpieces to draw")
                           ->transform(whole_number(1, kMaxWorkpieces));
  cmd->add_option("--out", o->out,
                  "Folder to write the set into (made if missing); refused if it holds a set, "
                  "unless --force")
      ->check(file_path());
  CLI::Option* config =
      cmd->add_option(
             "--config", o->config,
             "TOML file whose [generator] table sets the families' weights and every range "
             "(a manifest serves; see --print-default-config)")
          ->check(file_path());
  CLI::Option* set = cmd->add_option(
      "--set", o->assignments,
      "Set the line and tool the burrs are placed for, e.g. --set L=0.1 (repeatable; "
      "a burr starts at least w + 1 mm past x2_init and ends by L)");
  cmd->add_flag("--force", o->force,
                "Replace the manifest and profile files of the same names in --out");
  CLI::Option* print_config = cmd->add_flag(
      "--print-default-config", o->print_default_config,
      "Print the generator's default [generator] table, every key commented, and exit");
  add_run_set_options(cmd, *o, {seed, count, config, set, print_config});
  cmd->callback([o, &exit_code] { exit_code = run_workpieces(*o); });
}

}  // namespace deburr::cli
