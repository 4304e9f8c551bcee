#include "rule_statements.hpp"

#include <fmt/format.h>

#include <cmath>

#include "api/rule_tables.hpp"
#include "core/rule_base.hpp"

namespace deburr {

namespace {

// Inputs and changes in the units an engineer reads: millimetres for
// positions (and mm/s for the speed), SI otherwise.
struct DisplayUnit {
  double factor;
  std::string_view unit;
};

DisplayUnit input_unit(RuleInput input) {
  return input == RuleInput::v2 ? DisplayUnit{1e3, "mm/s"} : DisplayUnit{1e3, "mm"};
}

DisplayUnit output_unit(const RuleTableLayout& table) {
  return table.si_unit == "m" ? DisplayUnit{1e3, "mm"} : DisplayUnit{1, table.si_unit};
}

std::string adjusted_name(const RuleTableLayout& table) {
  if (table.name == "X1d") return "xd1";
  if (table.name == "X2d") return "xd2";
  return std::string(table.name);
}

RuleStatement rule_statement(const RuleBase& rules, const Genes& genes, const Settings& settings,
                             int t, int r) {
  const RuleTableLayout& table = rule_tables()[t];
  const DisplayUnit in = input_unit(table.input), out = output_unit(table);
  const std::string var(enum_name(table.input));
  auto x = [&](double v) { return fmt::format("{:g}", v * in.factor); };
  std::string condition;
  if (r == 0) {
    condition = fmt::format("{} < {} {}", var, x(table.upper(r)), in.unit);
  } else if (r + 1 == table.regions) {
    condition = fmt::format("{} >= {} {}", var, x(table.lower(r)), in.unit);
  } else {
    condition =
        fmt::format("{} in [{}, {}) {}", var, x(table.lower(r)), x(table.upper(r)), in.unit);
  }
  const double consequent = genes[table.first_gene + r];
  const double change = consequent * settings.scales()[t];
  std::string text =
      fmt::format("IF {} THEN {} {}= {:.4g} {} per control step", condition, adjusted_name(table),
                  change < 0 ? "-" : "+", std::abs(change * out.factor), out.unit);
  nlohmann::json edges = nlohmann::json::array();
  std::vector<std::string> edge_text;
  for (int j : {r - 1, r}) {
    if (j < 0 || j + 1 >= table.regions || rules.crisp()) continue;
    const RuleBase::Ramp& ramp = rules.ramp(t, j);
    edges.push_back({ramp.lo, ramp.lo + ramp.span});
    edge_text.push_back(fmt::format("{} to {}", x(ramp.lo), x(ramp.lo + ramp.span)));
  }
  if (!edge_text.empty()) {
    text += fmt::format("  (blends with its neighbours over {} {})", fmt::join(edge_text, " and "),
                        in.unit);
  }
  return {text,
          {{"table", table.name},
           {"rule", r + 1},
           {"input", var},
           {"lower", bound_json(table.lower(r))},
           {"upper", bound_json(table.upper(r))},
           {"blend_intervals", edges},
           {"table_units", consequent},
           {"si", change},
           {"unit", table.si_unit},
           {"statement", text}}};
}

}  // namespace

std::vector<RuleStatement> rule_statements(const Genes& genes, const Settings& settings) {
  const RuleBase rules(settings);
  std::vector<RuleStatement> statements;
  for (int t = 0; t < kTableCount; ++t) {
    for (int r = 0; r < rule_tables()[t].regions; ++r) {
      statements.push_back(rule_statement(rules, genes, settings, t, r));
    }
  }
  return statements;
}

nlohmann::json explanation_json(const Explanation& explanation, double shift) {
  const StoredIndividual& chosen = explanation.chosen;
  const BurrRemoval removal = burr_removal(chosen.results);
  nlohmann::json out = {{"run", explanation.run.id},
                        {"gen", chosen.gen},
                        {"idx", chosen.idx},
                        {"objective", explanation.run.objective},
                        {"fitness", explanation.report.fitness},
                        {"removed_frac", removal.removed_frac},
                        {"max_burr_left", removal.max_burr_left},
                        {"shift", shift}};
  for (const RuleInfluence& r : explanation.report.rules) {
    out["influence"].push_back(
        {{"table", rule_tables()[r.table].name},
         {"rule", r.region < 0 ? nlohmann::json(nullptr) : nlohmann::json(r.region + 1)},
         {"up", r.up},
         {"down", r.down}});
  }
  for (const RuleStatement& s : rule_statements(chosen.genes, explanation.job.settings)) {
    out["rules"].push_back(s.json);
  }
  return out;
}

}  // namespace deburr
