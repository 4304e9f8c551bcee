#include "settings_options.hpp"

namespace deburr::cli {

Settings settings_from_assignments(const std::vector<std::string>& assignments) {
  Settings settings;
  for (const std::string& assignment : assignments) apply_assignment(settings, assignment);
  settings.validate();
  return settings;
}

bool assigns(const std::vector<std::string>& assignments, std::string_view name) {
  for (std::string_view a : assignments) {
    std::string_view field = a.substr(0, a.find('='));
    while (!field.empty() && field.back() == ' ') field.remove_suffix(1);
    while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
    if (field == name) return true;
  }
  return false;
}

}  // namespace deburr::cli
