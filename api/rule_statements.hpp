// A run's learned rules in words: each rule as an IF-THEN statement in the
// units an engineer reads, and `deburr explain`'s answer, the statements
// beside how much each rule matters.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/rule_layout.hpp"
#include "core/settings.hpp"
#include "service/rule_analysis.hpp"

namespace deburr {

// One rule as a statement: "IF e1 in [-0.5, 0) mm THEN xd1 += 0.0123 mm per
// control step  (blends with its neighbours over -0.6 to -0.4 mm)".
struct RuleStatement {
  std::string text;
  // Its parts: table, rule (1-based), input, lower and upper bound (null
  // for an open end), blend_intervals, the consequent in table_units and in
  // si (of unit), and the statement's text.
  nlohmann::json json;
};

// Every rule of `genes` under `settings`, table by table, rule by rule.
std::vector<RuleStatement> rule_statements(const Genes& genes, const Settings& settings);

// `deburr explain RUN --json`: the chosen individual, the influence of each
// rule and table (its consequents moved by ±`shift` table units) and the
// chosen rules' statements.
nlohmann::json explanation_json(const Explanation& explanation, double shift);

}  // namespace deburr
