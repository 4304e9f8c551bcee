// Access to ../shared (reference results, the paper's Table 1) from tests.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace deburr::test {

// The path of `relative` under the shared folder, if that file exists.
std::optional<std::string> shared_file(const std::string& relative);

// The reference results (golden/reference-results.json), if present.
std::optional<nlohmann::json> golden_results();

}  // namespace deburr::test
