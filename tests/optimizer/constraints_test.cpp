#include "optimizer/constraints.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "optimizer/evolution_strategy.hpp"
#include "optimizer/random.hpp"

namespace deburr {
namespace {

// A violation of `total` with no bound's miss recorded.
Violation violation_totalling(double total) {
  Violation v;
  v.total = total;
  return v;
}

// A pass that left `burr_mm` of burr, gouged `gouge_mm` and pushed with
// `force` N at most (on F2).
EvaluationResult pass(double burr_mm, double gouge_mm, double force,
                      FailReason fail = FailReason::none) {
  EvaluationResult r;
  r.max_burr_left = burr_mm / 1000;
  r.max_gouge = gouge_mm / 1000;
  r.max_abs_f1 = force / 2;
  r.max_abs_f2 = force;
  r.fail_reason = fail;
  return r;
}

TEST(ConstraintViolation, SumsEachWorkpiecesExcessOverItsBound) {
  const Constraints bounds{0.1, 0.05, 40, std::nullopt};
  const std::vector<EvaluationResult> passes = {pass(0.15, 0.01, 50), pass(0.05, 0.1, 30)};
  const Violation v = constraint_violation(bounds, passes);
  // 0.05 / 0.1 (burr, first) + 0.05 / 0.05 (gouge, second) + 10 / 40 (force, first).
  EXPECT_NEAR(v.total, 0.5 + 1 + 0.25, 1e-12);
  EXPECT_FALSE(v.feasible());
  EXPECT_NEAR(*v.burr_left, 0.05, 1e-12);
  EXPECT_NEAR(*v.gouge, 0.05, 1e-12);
  EXPECT_NEAR(*v.max_force, 10, 1e-12);
}

TEST(ConstraintViolation, MetBoundsAreFeasibleWithTheirMargin) {
  const Constraints bounds{0.2, std::nullopt, 60, std::nullopt};
  const std::vector<EvaluationResult> passes = {pass(0.15, 3, 50), pass(0.2, 4, 30)};
  const Violation v = constraint_violation(bounds, passes);
  EXPECT_EQ(v.total, 0);
  EXPECT_TRUE(v.feasible());
  EXPECT_NEAR(*v.burr_left, 0, 1e-12);  // the second meets it exactly
  EXPECT_FALSE(v.gouge);                // no bound
  EXPECT_NEAR(*v.max_force, -10, 1e-12);
}

TEST(ConstraintViolation, AGougeBoundOfZeroCountsMillimetres) {
  const Constraints bounds{std::nullopt, 0.0, std::nullopt, std::nullopt};
  const std::vector<EvaluationResult> passes = {pass(1, 0.25, 1), pass(1, 0, 1)};
  EXPECT_NEAR(constraint_violation(bounds, passes).total, 0.25, 1e-12);
}

TEST(ConstraintViolation, AFailedPassAddsOneOnTopOfItsMeasures) {
  const Constraints bounds{1.0, std::nullopt, std::nullopt, std::nullopt};
  const std::vector<EvaluationResult> passes = {pass(0.5, 0, 0, FailReason::too_slow),
                                                pass(1.5, 0, 0, FailReason::unstable)};
  EXPECT_NEAR(constraint_violation(bounds, passes).total, kFailedPassViolation * 2 + 0.5, 1e-12);
}

TEST(ConstraintViolation, NoBoundsNoViolationWhateverThePassesDid) {
  const std::vector<EvaluationResult> passes = {pass(9, 9, 900, FailReason::force_limit)};
  const Violation v = constraint_violation(Constraints{}, passes);
  EXPECT_EQ(v.total, 0);
  EXPECT_FALSE(v.burr_left || v.gouge || v.max_force || v.removed);
}

// The share of burr removed is a lower bound: its excess is the share left
// beyond what the bound leaves, normalised by that, and its miss the bound
// less the share removed; removed = 1 counts the share left itself.
TEST(ConstraintViolation, TheShareRemovedIsALowerBoundWeighedByTheShareItLeaves) {
  Constraints bounds;
  bounds.removed = 0.975;
  std::vector<EvaluationResult> passes = {pass(0.01, 0, 1), pass(0.01, 0, 1)};
  passes[0].removed_frac = 0.75;  // 0.25 left where 0.025 may be
  passes[1].removed_frac = 0.99;
  const Violation v = constraint_violation(bounds, passes);
  EXPECT_NEAR(v.total, (0.25 - 0.025) / 0.025, 1e-9);
  EXPECT_NEAR(*v.removed, 0.975 - 0.75, 1e-12);
  EXPECT_FALSE(v.burr_left || v.gouge || v.max_force);
  passes[0].removed_frac = 0.98;
  EXPECT_TRUE(constraint_violation(bounds, passes).feasible());
  EXPECT_NEAR(*constraint_violation(bounds, passes).removed, 0.975 - 0.98, 1e-12);
  bounds.removed = 1;
  EXPECT_NEAR(constraint_violation(bounds, passes).total, 0.02 + 0.01, 1e-12);
}

TEST(RankedFitness, FeasibleAboveInfeasibleAndSmallerViolationHigher) {
  const double worst_feasible = ranked_fitness(-5e5, Violation{});
  const double slightly_infeasible = ranked_fitness(99, violation_totalling(0.01));
  const double very_infeasible = ranked_fitness(99, violation_totalling(3));
  EXPECT_EQ(worst_feasible, -5e5);  // a feasible individual's fitness unchanged
  EXPECT_GT(worst_feasible, slightly_infeasible);
  EXPECT_GT(slightly_infeasible, very_infeasible);
  EXPECT_TRUE(is_feasible_rank(worst_feasible));
  EXPECT_FALSE(is_feasible_rank(slightly_infeasible));
  EXPECT_NEAR(violation_of_rank(very_infeasible), 3, 1e-9);
  EXPECT_EQ(violation_of_rank(worst_feasible), 0);
}

TEST(RankedFitness, TheDefaultSettingsScoreAboveTheInfeasibleRank) {
  EXPECT_GT(lowest_score(Settings{}), kInfeasibleFitness);
  Settings steep;
  steep.p3_gouge = 300;
  EXPECT_LT(lowest_score(steep), kInfeasibleFitness);
}

TEST(RankedRoulette, NeverDrawsAnInfeasibleIndividualBesideAPositiveScore) {
  Rng rng = Rng::for_generation(1, 1);
  const std::vector<double> fitness = {ranked_fitness(50, violation_totalling(0.5)), 10, -3,
                                       ranked_fitness(0, violation_totalling(0.1))};
  std::vector<int> picks(4);
  for (int i = 0; i < 2000; ++i) ++picks[roulette(fitness, rng)];
  EXPECT_EQ(picks, (std::vector<int>{0, 2000, 0, 0}));
}

TEST(RankedRoulette, UniformOverTheFeasibleWhenNoScoreIsPositive) {
  Rng rng = Rng::for_generation(1, 2);
  const std::vector<double> fitness = {ranked_fitness(0, violation_totalling(0.5)), -1, 0,
                                       ranked_fitness(0, violation_totalling(0.1))};
  std::vector<int> picks(4);
  for (int i = 0; i < 20000; ++i) ++picks[roulette(fitness, rng)];
  EXPECT_EQ(picks[0] + picks[3], 0);
  EXPECT_NEAR(picks[1] / 20000.0, 0.5, 0.02);
}

TEST(RankedRoulette, WithNoneFeasibleInProportionToOneOverOnePlusViolation) {
  Rng rng = Rng::for_generation(1, 3);
  const std::vector<double> fitness = {ranked_fitness(0, violation_totalling(3)),
                                       ranked_fitness(0, violation_totalling(1))};
  std::vector<int> picks(2);
  for (int i = 0; i < 40000; ++i) ++picks[roulette(fitness, rng)];
  // Weights 1/4 and 1/2: a third and two thirds.
  EXPECT_NEAR(picks[0] / 40000.0, 1.0 / 3, 0.01);
}

}  // namespace
}  // namespace deburr
