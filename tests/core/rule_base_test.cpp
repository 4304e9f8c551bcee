#include "core/rule_base.hpp"

#include <gtest/gtest.h>

#include <numeric>

namespace deburr {
namespace {

Settings with_softness(double softness) {
  Settings s;
  s.softness = softness;
  return s;
}

// Input values that sweep a table's boundaries and the regions between.
std::vector<double> sweep(const RuleTableLayout& table) {
  std::span<const double> b = table.boundaries();
  double lo = b.front() - 2 * (b.back() - b.front()) - 1e-3;
  double hi = b.back() + 2 * (b.back() - b.front()) + 1e-3;
  std::vector<double> u;
  for (int i = 0; i <= 4000; ++i) u.push_back(lo + (hi - lo) * i / 4000);
  for (double bound : b) u.push_back(bound);
  return u;
}

TEST(RuleBase, MembershipsAreNonNegativeAndSumToOneEverywhere) {
  for (double softness : {0.0, 0.25, 0.5, 1.0}) {
    RuleBase rules(with_softness(softness));
    for (int t = 0; t < kTableCount; ++t) {
      for (double u : sweep(rule_tables()[t])) {
        std::array<double, kMaxRegions> mu = rules.memberships(t, u);
        for (double m : mu) EXPECT_GE(m, 0.0) << "table " << t << " u " << u;
        EXPECT_NEAR(std::accumulate(mu.begin(), mu.end(), 0.0), 1.0, 1e-12)
            << "table " << t << " u " << u << " softness " << softness;
      }
    }
  }
}

TEST(RuleBase, OutputIsTheMembershipWeightedSumOfConsequents) {
  RuleBase rules(with_softness(0.5));
  const Genes& genes = table1_chromosome(0);
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& table = rule_tables()[t];
    for (double u : sweep(table)) {
      std::array<double, kMaxRegions> mu = rules.memberships(t, u);
      double expected = 0;
      for (int r = 0; r < table.regions; ++r) expected += mu[r] * genes[table.first_gene + r];
      EXPECT_NEAR(rules.table_output(t, genes, u), expected, 1e-12);
    }
  }
}

TEST(RuleBase, SoftnessZeroReproducesTheCrispTable) {
  RuleBase rules(with_softness(0));
  const Genes& genes = table1_chromosome(2);
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& table = rule_tables()[t];
    std::span<const double> b = table.boundaries();
    for (int r = 0; r < table.regions; ++r) {
      double consequent = genes[table.first_gene + r];
      // Lower bounds are inclusive: exactly on a bound is the upper region.
      if (r > 0) {
        EXPECT_EQ(rules.table_output(t, genes, b[r - 1]), consequent);
      }
      double inside = r == 0                   ? b[0] - 1e-3
                      : r + 1 == table.regions ? b[r - 1] + 1e-3
                                               : (b[r - 1] + b[r]) / 2;
      EXPECT_EQ(rules.table_output(t, genes, inside), consequent) << table.name << " region " << r;
    }
  }
}

TEST(RuleBase, ExactlyOnABoundaryEachSideWeighsHalf) {
  RuleBase rules(with_softness(0.5));
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& table = rule_tables()[t];
    for (int j = 0; j + 1 < table.regions; ++j) {
      double u = table.boundaries()[j];
      std::array<double, kMaxRegions> mu = rules.memberships(t, u);
      EXPECT_NEAR(mu[j], 0.5, 1e-12) << table.name << " boundary " << j;
      EXPECT_NEAR(mu[j + 1], 0.5, 1e-12) << table.name << " boundary " << j;
    }
  }
}

TEST(RuleBase, RampHalfWidthIsSoftnessTimesHalfTheNarrowerNeighbour) {
  RuleBase rules(with_softness(0.5));
  // M1: regions (-inf,-5e-4) [-5e-4,0) [0,1e-3) [1e-3,2e-3) [2e-3,3e-3) [3e-3,inf).
  // Boundary -5e-4: the open region takes its neighbour's width 5e-4, so
  // hw = 0.5 * 5e-4 / 2.
  EXPECT_DOUBLE_EQ(rules.ramp(0, 0).span, 2 * 1.25e-4);
  EXPECT_DOUBLE_EQ(rules.ramp(0, 0).lo, -5e-4 - 1.25e-4);
  // Boundary 0: neighbours 5e-4 and 1e-3 wide.
  EXPECT_DOUBLE_EQ(rules.ramp(0, 1).span, 2 * 1.25e-4);
  // Boundary 3e-3: neighbour 1e-3, the open region takes 1e-3 too.
  EXPECT_DOUBLE_EQ(rules.ramp(0, 4).span, 2 * 2.5e-4);
  // Just outside a ramp the rules are crisp.
  const Genes& genes = table1_chromosome(0);
  EXPECT_EQ(rules.table_output(0, genes, -5e-4 - 1.26e-4), genes[0]);
  EXPECT_EQ(rules.table_output(0, genes, -5e-4 + 1.26e-4), genes[1]);
}

TEST(RuleBase, DeltasAreTableOutputsTimesScalesInChromosomeOrder) {
  Settings settings;
  RuleBase rules(settings);
  const Genes& genes = table1_chromosome(4);
  const double e1 = 1.7e-3, v2 = 0.04, e2 = 0.02;
  std::array<double, kTableCount> d = rules.deltas(genes, e1, v2, e2);
  std::array<double, kTableCount> inputs = {e1, v2, e1, v2, e1, v2, e1, e2};
  for (int t = 0; t < kTableCount; ++t) {
    // Away from every ramp a table's output is its region's consequent, the
    // region found here from the layout alone: a table read with another
    // table's input, genes or scale fails this.
    const RuleTableLayout& table = rule_tables()[t];
    int region = 0;
    while (region + 1 < table.regions && inputs[t] >= table.upper(region)) ++region;
    for (int b = 0; b + 1 < table.regions; ++b) {
      const RuleBase::Ramp& ramp = rules.ramp(t, b);
      ASSERT_TRUE(inputs[t] < ramp.lo || inputs[t] > ramp.lo + ramp.span)
          << table.name << ": the input lies on a ramp; choose another";
    }
    EXPECT_DOUBLE_EQ(d[t], genes[table.first_gene + region] * settings.scales()[t]) << table.name;
  }
  // Spot check by hand: e1 = 1.7e-3 lies in M1 region 4 [1e-3, 2e-3), outside
  // the ramps (hw 2.5e-4), so dM1 = 9 * 5e-4.
  EXPECT_DOUBLE_EQ(d[0], 9 * 5e-4);
}

TEST(RuleLayout, ThirtyFourGenesInTableOrder) {
  int next = 0;
  for (const RuleTableLayout& table : rule_tables()) {
    EXPECT_EQ(table.first_gene, next) << table.name;
    next += table.regions;
    std::span<const double> b = table.boundaries();
    for (std::size_t j = 1; j < b.size(); ++j) EXPECT_LT(b[j - 1], b[j]) << table.name;
  }
  EXPECT_EQ(next, kGeneCount);
}

}  // namespace
}  // namespace deburr
