#include "settings_options.hpp"

namespace deburr::cli {

Settings settings_from_assignments(const std::vector<std::string>& assignments) {
  Settings settings;
  for (const std::string& assignment : assignments) apply_assignment(settings, assignment);
  settings.validate();
  return settings;
}

}  // namespace deburr::cli
