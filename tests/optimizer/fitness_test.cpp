// A chromosome's fitness from its case scores (SPEC 6): the mean, the min and
// the CVaR, the mean of the worst k = min(n, max(1, ceil(alpha n))) scores.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "optimizer/job.hpp"
#include "optimizer/population_evaluator.hpp"
#include "optimizer/random.hpp"
#include "support/same_result.hpp"

namespace deburr {
namespace {

// Results holding only these scores, in case order.
std::vector<EvaluationResult> results_of(const std::vector<double>& scores) {
  std::vector<EvaluationResult> results(scores.size());
  for (std::size_t c = 0; c < scores.size(); ++c) results[c].score = scores[c];
  return results;
}

// n scores in [-50, 100), from a stream of its own for each n (negative
// scores and a wide range, so that the order of a sum shows).
std::vector<EvaluationResult> random_results(int n) {
  Rng rng = Rng::for_generation(2024, static_cast<std::uint64_t>(n));
  std::vector<double> scores;
  for (int c = 0; c < n; ++c) scores.push_back(rng.uniform(-50, 100));
  return results_of(scores);
}

// The scores 1 .. n, shuffled: the mean of the worst k of them is (k + 1) / 2,
// so a cvar tells which k it took.
std::vector<EvaluationResult> shuffled_ranks(int n) {
  std::vector<double> scores;
  for (int c = 1; c <= n; ++c) scores.push_back(c);
  Rng rng = Rng::for_generation(7, static_cast<std::uint64_t>(n));
  for (int c = n - 1; c > 0; --c) std::swap(scores[c], scores[rng.below(c + 1)]);
  return results_of(scores);
}

// The k a cvar of shuffled_ranks(n) took.
double worst_count(int n, double alpha) { return 2 * cvar_score(shuffled_ranks(n), alpha) - 1; }

TEST(Fitness, CvarAtAlphaOneIsTheMeanToRounding) {
  for (int n = 1; n <= 20; ++n) {
    SCOPED_TRACE(n);
    const std::vector<EvaluationResult> results = random_results(n);
    EXPECT_NEAR(cvar_score(results, 1), mean_score(results), 1e-12);
  }
}

TEST(Fitness, CvarAtAlphaOfAtMostOneCaseIsTheMinExactly) {
  for (int n = 1; n <= 20; ++n) {
    SCOPED_TRACE(n);
    const std::vector<EvaluationResult> results = random_results(n);
    for (double alpha : {1.0 / n, 0.5 / n, 1e-300}) {
      EXPECT_TRUE(same_bits(cvar_score(results, alpha), min_score(results))) << alpha;
    }
  }
}

TEST(Fitness, CvarAveragesTheWorstCeilAlphaTimesNScores) {
  // alpha n is the double product: 0.2 * 10 and 0.3 * 10 are exactly 2 and 3
  // (0.3's rounding error is lost in the product), 0.28 * 25 is
  // 7.000000000000001, whose ceiling is 8.
  ASSERT_EQ(0.3 * 10, 3.0);
  ASSERT_GT(0.28 * 25, 7.0);
  EXPECT_NEAR(worst_count(10, 0.2), 2, 1e-12);
  EXPECT_NEAR(worst_count(10, 0.3), 3, 1e-12);
  EXPECT_NEAR(worst_count(10, 0.21), 3, 1e-12);
  EXPECT_NEAR(worst_count(25, 0.28), 8, 1e-12);
  EXPECT_NEAR(worst_count(10, 1), 10, 1e-12);
  EXPECT_NEAR(worst_count(10, 0.999), 10, 1e-12);
  EXPECT_NEAR(worst_count(1, 0.2), 1, 1e-12);
  EXPECT_NEAR(worst_count(3, 1e-300), 1, 1e-12);
}

TEST(Fitness, CvarSumsTheWorstScoresAscendingEachOverK) {
  // The worst two of four, 1 and 2 in that order: 1/2 + 2/2, not the sum over 2.
  const std::vector<EvaluationResult> results = results_of({4, 2, 3, 1});
  EXPECT_TRUE(same_bits(cvar_score(results, 0.5), 1.0 / 2 + 2.0 / 2));
  const std::vector<EvaluationResult> thirds = results_of({0.7, 0.1, 0.3, 0.9});
  EXPECT_TRUE(same_bits(cvar_score(thirds, 0.75), 0.1 / 3 + 0.3 / 3 + 0.7 / 3));
}

TEST(Fitness, EqualScoresKeepTheirCaseOrder) {
  // +0 and -0 are equal scores that differ in their bits: the worst one is
  // the first of them in case order, as the min takes it.
  const double positive = 0.0, negative = -0.0;
  for (const std::vector<double>& scores :
       {std::vector<double>{positive, negative, 5}, std::vector<double>{5, negative, positive}}) {
    const std::vector<EvaluationResult> results = results_of(scores);
    const double first_zero = scores[0] == 0 ? scores[0] : scores[1];
    EXPECT_TRUE(same_bits(cvar_score(results, 0.2), first_zero));
    EXPECT_TRUE(same_bits(min_score(results), first_zero));
  }
}

TEST(Fitness, TheAggregationChoosesTheFigureAndCvarTakesItsAlpha) {
  const std::vector<EvaluationResult> results = results_of({6, 3, 9, 0});
  EXPECT_EQ(aggregate_fitness(results, Aggregation::mean, 0.5), 4.5);
  EXPECT_EQ(aggregate_fitness(results, Aggregation::min, 0.5), 0);
  EXPECT_EQ(aggregate_fitness(results, Aggregation::cvar, 0.5), 1.5);
  EXPECT_EQ(aggregate_fitness(results, Aggregation::cvar, 0.75), 3);
  const CaseScoreSummary summary = case_score_summary(results, 0.75);
  EXPECT_EQ(summary.mean, 4.5);
  EXPECT_EQ(summary.min, 0);
  EXPECT_EQ(summary.cvar, 3);
  Job job;
  job.fitness = Aggregation::cvar;
  job.cvar_alpha = 0.5;
  EXPECT_EQ(make_problem(job).fitness(results), 1.5);
}

}  // namespace
}  // namespace deburr
