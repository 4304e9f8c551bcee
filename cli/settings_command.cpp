// deburr settings: every setting --set and job files accept, with its default.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "core/numbers.hpp"
#include "core/settings.hpp"

namespace deburr::cli {

namespace {

int run_settings(bool json) {
  const Settings defaults;
  if (json) {
    nlohmann::json out = nlohmann::json::array();
    for (const SettingField& field : setting_fields()) {
      out.push_back({{"name", field.name},
                     {"default", setting_value(defaults, field)},
                     {"min", field.min},
                     {"min_exclusive", field.min_exclusive},
                     {"max", field.max},
                     {"help", field.help}});
    }
    std::cout << out.dump() << '\n';
    return 0;
  }
  std::cout << fmt::format("{:<11} {:>10}  {:<20} {}\n", "name", "default", "range", "meaning");
  for (const SettingField& field : setting_fields()) {
    std::cout << fmt::format("{:<11} {:>10}  {:<20} {}\n", field.name,
                             format_number(setting_value(defaults, field)), range_text(field),
                             field.help);
  }
  return 0;
}

}  // namespace

void add_settings_command(CLI::App& app, int& exit_code) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd =
      app.add_subcommand("settings", "List every setting (name, default, allowed range, meaning).");
  cmd->add_flag("--json", *json, "Print the list as JSON");
  cmd->callback([json, &exit_code] { exit_code = run_settings(*json); });
}

}  // namespace deburr::cli
