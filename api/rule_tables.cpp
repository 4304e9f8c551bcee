#include "rule_tables.hpp"

#include <fmt/format.h>

#include <cmath>

namespace deburr {

namespace {

std::string input_meaning(RuleInput input) {
  switch (input) {
    case RuleInput::e1:
      return "e1 = xd1 - x1 [m]";
    case RuleInput::v2:
      return "v2 = dx2/dt [m/s]";
    case RuleInput::e2:
      return "e2 = xd2 - x2 [m]";
  }
  return "";
}

std::string bound_text(double value) {
  return std::isinf(value) ? (value < 0 ? "-inf" : "inf") : fmt::format("{:g}", value);
}

// Not "si_value": <signal.h> defines that name as a macro.
struct Region {
  double lower, upper, table_value, value_in_si;
};

std::vector<Region> regions(const RuleTableLayout& table, const Genes& genes, double scale) {
  std::vector<Region> out;
  for (int r = 0; r < table.regions; ++r) {
    double value = genes[table.first_gene + r];
    out.push_back({table.lower(r), table.upper(r), value, value * scale});
  }
  return out;
}

}  // namespace

std::string rule_tables_text(const Genes& genes, const Settings& settings) {
  std::string text;
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& table = rule_tables()[t];
    const double scale = settings.scales()[t];
    text += fmt::format("{}: change per control step, by {} (1 table unit = {:g} {})\n", table.name,
                        input_meaning(table.input), scale, table.si_unit);
    text += fmt::format("  {:<6} {:<26} {:>12} {:>16}\n", "region", "range", "table units", "SI");
    int number = 1;
    for (const Region& r : regions(table, genes, scale)) {
      std::string range = fmt::format("[{}, {})", bound_text(r.lower), bound_text(r.upper));
      text += fmt::format("  {:<6} {:<26} {:>12.6g} {:>12.6g} {}\n", number++, range, r.table_value,
                          r.value_in_si, table.si_unit);
    }
  }
  return text;
}

nlohmann::json bound_json(double bound) {
  return std::isinf(bound) ? nlohmann::json(nullptr) : nlohmann::json(bound);
}

nlohmann::json rule_tables_json(const Genes& genes, const Settings& settings) {
  nlohmann::json out = nlohmann::json::array();
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& table = rule_tables()[t];
    nlohmann::json entry = {{"table", table.name},
                            {"input", enum_name(table.input)},
                            {"input_meaning", input_meaning(table.input)},
                            {"scale", settings.scales()[t]},
                            {"unit", table.si_unit}};
    for (const Region& r : regions(table, genes, settings.scales()[t])) {
      entry["regions"].push_back({{"lower", bound_json(r.lower)},
                                  {"upper", bound_json(r.upper)},
                                  {"table_units", r.table_value},
                                  {"si", r.value_in_si}});
    }
    out.push_back(entry);
  }
  return out;
}

}  // namespace deburr
