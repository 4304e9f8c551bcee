#include "rule_base.hpp"

#include <algorithm>

namespace deburr {

RuleBase::RuleBase(const Settings& settings)
    : scales_(settings.scales()), crisp_(settings.softness == 0) {
  for (int t = 0; t < kTableCount; ++t) {
    std::span<const double> b = rule_tables()[t].boundaries();
    const int n = static_cast<int>(b.size());
    for (int j = 0; j < n; ++j) {
      // Widths of the regions on either side; an open-ended region takes its
      // finite neighbour's width.
      double lower_width = j > 0 ? b[j] - b[j - 1] : (n > 1 ? b[1] - b[0] : 0);
      double upper_width = j + 1 < n ? b[j + 1] - b[j] : (n > 1 ? b[j] - b[j - 1] : 0);
      double hw = settings.softness * std::min(lower_width, upper_width) / 2;
      ramps_[t][j] = {b[j], b[j] - hw, 2 * hw};
    }
  }
}

double RuleBase::upper_weight(int table, int boundary, double u) const {
  const Ramp& r = ramps_[table][boundary];
  if (crisp_) return u >= r.bound ? 1.0 : 0.0;
  return std::clamp((u - r.lo) / r.span, 0.0, 1.0);
}

double RuleBase::table_output(int table, const Genes& genes, double u) const {
  const RuleTableLayout& layout = rule_tables()[table];
  const double* p = genes.data() + layout.first_gene;
  double out = p[0];
  for (int j = 0; j + 1 < layout.regions; ++j) out += upper_weight(table, j, u) * (p[j + 1] - p[j]);
  return out;
}

std::array<double, kTableCount> RuleBase::deltas(const Genes& genes, double e1, double v2,
                                                 double e2) const {
  std::array<double, kTableCount> result{};
  for (int t = 0; t < kTableCount; ++t) {
    RuleInput input = rule_tables()[t].input;
    double u = input == RuleInput::e1 ? e1 : input == RuleInput::v2 ? v2 : e2;
    result[t] = table_output(t, genes, u) * scales_[t];
  }
  return result;
}

std::array<double, kMaxRegions> RuleBase::memberships(int table, double u) const {
  std::array<double, kMaxRegions> mu{};
  const int regions = rule_tables()[table].regions;
  double below = 1;  // weight of "at or above the previous boundary"
  for (int j = 0; j + 1 < regions; ++j) {
    double above = upper_weight(table, j, u);
    mu[j] = below - above;
    below = above;
  }
  mu[regions - 1] = below;
  return mu;
}

}  // namespace deburr
