#include "optimizer/nlopt_refiner.hpp"

#include <gtest/gtest.h>

#include "core/input_error.hpp"
#include "core/simulator.hpp"
#include "optimizer/job.hpp"

namespace deburr {
namespace {

struct Points : RefinementObserver {
  std::vector<std::pair<double, double>> seen;  // fitness, best so far
  std::vector<Genes> genes;
  void on_evaluation(int n, const Genes& g, double fitness, double best) override {
    EXPECT_EQ(n, static_cast<int>(seen.size()) + 1);
    seen.emplace_back(fitness, best);
    genes.push_back(g);
  }
};

class Refiner : public ::testing::Test {
 protected:
  Job job;
  Problem problem = make_problem(job);
  ThreadPoolEvaluator evaluator{problem, 2};
  std::atomic<bool> interrupt{false};

  RefineResult run(const std::string& algorithm, int budget, Points& points) {
    RefineConfig config;
    config.algorithm = algorithm;
    config.max_evals = budget;
    return refine(problem, evaluator, table1_chromosome(1), config, points, interrupt);
  }
};

// Under constraints NLopt maximises the ranked fitness: every evaluation it
// reports is the ranked fitness of its chromosome's results, so one that
// misses a bound reports below -1e6.
TEST_F(Refiner, UnderConstraintsEachEvaluationIsTheRankedFitness) {
  problem.constraints = {0.05, std::nullopt, std::nullopt,
                         std::nullopt};  // Table-1 chromosome 1 leaves more
  Points points;
  const RefineResult r = run("LN_BOBYQA", 12, points);
  ASSERT_EQ(points.genes.size(), 12u);
  std::vector<EvaluationResult> results(1);
  for (std::size_t i = 0; i < points.genes.size(); ++i) {
    evaluator.evaluate(std::span(&points.genes[i], 1), results);
    EXPECT_EQ(points.seen[i].first, problem.ranked_fitness(results));
  }
  EXPECT_LT(r.start_fitness, kInfeasibleFitness);
}

TEST_F(Refiner, EveryAlgorithmStaysInBoundsAndReportsEveryEvaluation) {
  for (std::string_view algorithm : refine_algorithms()) {
    Points points;
    RefineResult r = run(std::string(algorithm), 40, points);
    EXPECT_GT(r.evaluations, 0) << algorithm;
    EXPECT_LE(r.evaluations, 40) << algorithm;
    EXPECT_EQ(static_cast<int>(points.seen.size()), r.evaluations) << algorithm;
    EXPECT_FALSE(r.return_code.empty());
    double best = points.seen.front().first;
    for (auto [fitness, so_far] : points.seen) {
      best = std::max(best, fitness);
      EXPECT_EQ(so_far, best) << algorithm;
    }
    EXPECT_EQ(r.best_fitness, best);
    EXPECT_EQ(r.start_fitness, points.seen.front().first);
    for (const Genes& g : points.genes) {
      for (double gene : g) {
        EXPECT_GE(gene, -100);
        EXPECT_LE(gene, 100);
      }
    }
  }
}

TEST_F(Refiner, LocalAlgorithmsStartFromTheGivenChromosomeAndImproveOnIt) {
  Points points;
  RefineResult r = run("LN_BOBYQA", 150, points);
  EXPECT_EQ(points.genes.front(), table1_chromosome(1));
  EXPECT_EQ(r.return_code, "MAXEVAL_REACHED");
  EXPECT_EQ(r.evaluations, 150);
  EXPECT_GT(r.best_fitness, r.start_fitness);
  // The reported best is what the simulator gives for those genes.
  Workspace ws;
  EXPECT_EQ(evaluate(problem.model, r.best, problem.cases[0], ws).score, r.best_fitness);
}

TEST_F(Refiner, RepeatableIncludingTheStochasticGlobalAlgorithms) {
  for (const char* algorithm : {"LN_SBPLX", "GN_ISRES", "GN_ESCH", "GN_CRS2_LM"}) {
    Points a, b;
    run(algorithm, 30, a);
    run(algorithm, 30, b);
    EXPECT_EQ(a.seen, b.seen) << algorithm;
  }
}

TEST_F(Refiner, AnInterruptStopsIt) {
  interrupt = true;
  Points points;
  RefineResult r = run("LN_NELDERMEAD", 100, points);
  EXPECT_EQ(r.return_code, "FORCED_STOP");
  EXPECT_EQ(r.evaluations, 0);
}

TEST(RefineConfig, BadValuesAreErrors) {
  RefineConfig config;
  config.algorithm = "LD_LBFGS";
  EXPECT_THROW(config.validate(), InputError);
  config = RefineConfig{};
  config.max_evals = 0;
  EXPECT_THROW(config.validate(), InputError);
  config = RefineConfig{};
  config.step = 0;
  EXPECT_THROW(config.validate(), InputError);
}

}  // namespace
}  // namespace deburr
