// deburr workpieces: draws a seeded set of workpieces and writes it out as
// profile CSV files and a manifest a job can name.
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

int run_workpieces(const WorkpiecesOptions& o) {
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

}  // namespace

void add_workpieces_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<WorkpiecesOptions>();
  CLI::App* cmd = app.add_subcommand(
      "workpieces",
      "Draw a seeded workpiece set and write its profiles and manifest\n"
      "Each workpiece is a burr profile of one family (ramp, step, spike, gap, sawtooth, rough, "
      "multi) with its own process settings (Be1, Be2, Ke1, Ke2, C_fri, kb, sigma, x1_init), "
      "drawn from the seed alone: the same seed gives the same set, and workpiece i the same "
      "whatever --count is. Writes DIR/<name>.csv for each and DIR/workpieces.toml, which names "
      "them with their settings, the seed and the generator configuration; a job file can name "
      "it. docs/MODEL.md gives each family's distributions.");
  cmd->add_option("--seed", o->seed, "Random seed")
      ->capture_default_str()
      ->transform(whole_number(job_key("", "seed")));
  cmd->add_option("--count", o->count, "How many workpieces to draw")
      ->transform(whole_number(1, kMaxWorkpieces));
  cmd->add_option("--out", o->out,
                  "Folder to write the set into (made if missing); refused if it holds a set, "
                  "unless --force")
      ->check(file_path());
  cmd->add_option("--config", o->config,
                  "TOML file whose [generator] table sets the families' weights and every range "
                  "(a manifest serves; see --print-default-config)")
      ->check(file_path());
  cmd->add_option("--set", o->assignments,
                  "Set the line and tool the burrs are placed for, e.g. --set L=0.1 (repeatable; "
                  "a burr starts at least w + 1 mm past x2_init and ends by L)");
  cmd->add_flag("--force", o->force,
                "Replace the manifest and profile files of the same names in --out");
  cmd->add_flag("--print-default-config", o->print_default_config,
                "Print the generator's default [generator] table, every key commented, and exit");
  cmd->callback([o, &exit_code] { exit_code = run_workpieces(*o); });
}

}  // namespace deburr::cli
