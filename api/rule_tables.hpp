// A rule base laid out like the paper's Table 1: per table, its regions with
// their bounds and each consequent in table units and in SI units.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/rule_layout.hpp"
#include "core/settings.hpp"

namespace deburr {

std::string rule_tables_text(const Genes& genes, const Settings& settings);

nlohmann::json rule_tables_json(const Genes& genes, const Settings& settings);

// A region bound as JSON: the number, or null for an open end (±inf).
nlohmann::json bound_json(double bound);

}  // namespace deburr
