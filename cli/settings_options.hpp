// Settings from the command line: SPEC defaults overridden by --set name=value.
#pragma once

#include <string>
#include <vector>

#include "core/settings.hpp"

namespace deburr::cli {

// The defaults with each "name=value" applied in order. Throws InputError.
Settings settings_from_assignments(const std::vector<std::string>& assignments);

}  // namespace deburr::cli
