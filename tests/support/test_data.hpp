// The reference data the tests check against, kept in tests/data: the golden
// results of an independent implementation of SPEC.md with their profiles,
// and the paper's Table 1. The originals live in ../shared beside a checkout,
// when there is one.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace deburr::test {

// The path of `relative` under tests/data.
std::string data_path(const std::string& relative);

// tests/data/golden/reference-results.json, parsed.
nlohmann::json golden_results();

// The path of `relative` under ../shared, if that file exists there.
std::optional<std::string> shared_file(const std::string& relative);

}  // namespace deburr::test
