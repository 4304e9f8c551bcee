// The structure of the rule base (SPEC 5): eight rule tables, one per adjusted
// impedance parameter, each reading one input variable and splitting it into
// crisp regions at the bounds of the paper's Table 1. A chromosome holds one
// consequent per region: 34 genes in table order.
#pragma once

#include <array>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include "core/enum_names.hpp"

namespace deburr {

inline constexpr int kTableCount = 8;
inline constexpr int kGeneCount = 34;
inline constexpr int kMaxRegions = 6;

using Genes = std::array<double, kGeneCount>;

// The variable a table reads: e1 = xd1 - x1, v2 = dx2/dt, e2 = xd2 - x2.
enum class RuleInput { e1, v2, e2 };

constexpr std::array<EnumName<RuleInput>, 3> enum_names(RuleInput) {
  return {{{RuleInput::e1, "e1"}, {RuleInput::v2, "v2"}, {RuleInput::e2, "e2"}}};
}

struct RuleTableLayout {
  std::string_view name;  // "M1" ... "X2d"
  RuleInput input;
  std::string_view si_unit;                    // unit of the adjusted parameter
  int first_gene;                              // index of region 1's consequent in Genes
  int regions;                                 // number of regions (and genes)
  std::array<double, kMaxRegions - 1> bounds;  // ascending boundaries; regions-1 used

  std::span<const double> boundaries() const { return {bounds.data(), std::size_t(regions - 1)}; }
  // Region r's bounds, lower inclusive; -inf and inf at the open ends.
  double lower(int r) const {
    return r == 0 ? -std::numeric_limits<double>::infinity() : bounds[r - 1];
  }
  double upper(int r) const {
    return r + 1 == regions ? std::numeric_limits<double>::infinity() : bounds[r];
  }
};

// The eight tables in chromosome order.
std::span<const RuleTableLayout, kTableCount> rule_tables();

// The ten initial chromosomes of Table 1 (index 0 is the paper's c1).
inline constexpr int kTable1Count = 10;
const Genes& table1_chromosome(int index);

// All ten, in order: the paper's initial population.
std::vector<Genes> table1_chromosomes();

}  // namespace deburr
