// RuleBase: the fuzzy-softened rule tables (SPEC 5), built once from Settings
// (softness and scales) and then evaluated for any chromosome. Zero-order TSK:
// each boundary becomes a linear ramp, memberships form a Ruspini partition,
// and a table's output is the membership-weighted sum of its consequents.
#pragma once

#include <array>

#include "rule_layout.hpp"
#include "settings.hpp"

namespace deburr {

class RuleBase {
 public:
  explicit RuleBase(const Settings& settings);

  // Output of table `table` for input value `u`, in table units.
  double table_output(int table, const Genes& genes, double u) const;

  // The eight SI-unit changes (M1, M2, B1, B2, K1, K2, xd1, xd2) for the
  // inputs of one control instant.
  std::array<double, kTableCount> deltas(const Genes& genes, double e1, double v2, double e2) const;

  // Memberships of `u` in each region of `table` (entries past the table's
  // region count are 0). They are non-negative and sum to 1.
  std::array<double, kMaxRegions> memberships(int table, double u) const;

  // The interval [b - hw, b + hw] over which boundary `boundary` of `table`
  // ramps from one region to the next (hw = 0 for crisp rules).
  struct Ramp {
    double bound;  // b
    double lo;     // b - hw
    double span;   // 2 hw
  };
  const Ramp& ramp(int table, int boundary) const { return ramps_[table][boundary]; }

  bool crisp() const { return crisp_; }

 private:
  // Weight ρ of the upper region at boundary `boundary` of `table`.
  double upper_weight(int table, int boundary, double u) const;

  std::array<std::array<Ramp, kMaxRegions - 1>, kTableCount> ramps_{};
  std::array<double, kTableCount> scales_{};
  bool crisp_;
};

}  // namespace deburr
