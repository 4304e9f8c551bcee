// Settings from the command line: SPEC defaults overridden by --set name=value.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/settings.hpp"

namespace deburr::cli {

// The defaults with each "name=value" applied in order. Throws InputError.
Settings settings_from_assignments(const std::vector<std::string>& assignments);

// Whether one of the "name=value" `assignments` sets `name`.
bool assigns(const std::vector<std::string>& assignments, std::string_view name);

}  // namespace deburr::cli
