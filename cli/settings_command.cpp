// deburr settings: every setting --set and job files accept, with its default.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/output.hpp"
#include "core/numbers.hpp"
#include "core/settings.hpp"

namespace deburr::cli {

namespace {

int run_settings(bool json) {
  const Settings defaults;
  if (json) {
    nlohmann::json out = nlohmann::json::array();
    for (const SettingField& field : setting_fields()) {
      nlohmann::json entry = {{"name", field.name}, {"help", field.help}};
      if (field.is_choice()) {
        entry["default"] = setting_text(defaults, field);
        entry["choices"] = field.choices();
      } else {
        entry["default"] = setting_value(defaults, field);
        entry["min"] = field.min;
        entry["min_exclusive"] = field.min_exclusive;
        entry["max"] = field.max;
      }
      out.push_back(entry);
    }
    print_json(out);
    return 0;
  }
  std::cout << fmt::format("{:<11} {:>10}  {:<20} {}\n", "name", "default", "range", "meaning");
  for (const SettingField& field : setting_fields()) {
    std::cout << fmt::format("{:<11} {:>10}  {:<20} {}\n", field.name,
                             setting_text(defaults, field), range_text(field), field.help);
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
