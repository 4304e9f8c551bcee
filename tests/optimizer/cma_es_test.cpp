#include "optimizer/cma_es.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <optional>

#include "optimizer/job.hpp"
#include "optimizer/training.hpp"

namespace deburr {
namespace {

TEST(CmaEs, GenerationZeroIsTableOneAndTheMeanStartsAtItsBest) {
  CmaesConfig config;
  CmaEs cma(config, 4, table1_chromosomes());
  Proposal p0 = cma.ask();
  EXPECT_EQ(p0.population, table1_chromosomes());
  std::vector<double> fitness = {1, 2, 9, 3, 9, 0, 0, 0, 0, 0};
  cma.tell(fitness);
  for (int i = 0; i < kGeneCount; ++i) EXPECT_EQ(cma.mean()[i], table1_chromosome(2)[i]);
  Proposal p1 = cma.ask();
  EXPECT_EQ(p1.generation, 1);
  EXPECT_EQ(static_cast<int>(p1.population.size()), config.lambda);
}

TEST(CmaEs, SamplesStayInsideTheBounds) {
  CmaesConfig config;
  config.sigma = 500;  // most samples fall outside and are projected
  CmaEs cma(config, 4, table1_chromosomes());
  cma.ask();
  cma.tell(std::vector<double>(10, 1.0));
  for (int g = 1; g < 5; ++g) {
    Proposal p = cma.ask();
    std::vector<double> fitness;
    for (const Genes& genes : p.population) {
      for (double gene : genes) {
        EXPECT_GE(gene, -100);
        EXPECT_LE(gene, 100);
      }
      fitness.push_back(-std::abs(genes[0]));
    }
    cma.tell(fitness);
  }
}

TEST(CmaEs, SavedStateRestoresTheSameNextGeneration) {
  CmaesConfig config;
  CmaEs a(config, 8, table1_chromosomes()), b(config, 8, table1_chromosomes());
  for (int g = 0; g < 4; ++g) {
    Proposal p = a.ask();
    std::vector<double> fitness;
    for (const Genes& genes : p.population) fitness.push_back(genes[5] - std::abs(genes[7]));
    a.tell(fitness);
  }
  // Through JSON text, as storage keeps it.
  b.restore(3, {}, {}, nlohmann::json::parse(a.save_state().dump()));
  EXPECT_EQ(a.ask().population, b.ask().population);
}

// The stall of the rank-one path (h_sigma) at the first update, against
// Hansen's tutorial computed here: with n = 34, lambda = 14, mu = 7 and
// log weights, h_sigma = ||p_sigma|| / sqrt(1 - (1 - c_sigma)^2) / E||N(0, I)||
// < 1.4 + 2 / (n + 1). The old path is set so that the ratio is 1.6: h_sigma
// is false and the new p_c stays 0. Read with exponent 4 (the generation
// counter one ahead), the ratio would be 1.25 and p_c would move.
TEST(CmaEs, TheFirstUpdateStallsThePathAsTheTutorialSays) {
  const int n = kGeneCount;
  Eigen::VectorXd w(7);
  for (int i = 0; i < 7; ++i) w[i] = std::log(7.5) - std::log(i + 1.0);
  w /= w.sum();
  const double mu_eff = 1 / w.squaredNorm();
  const double c_sigma = (mu_eff + 2) / (n + mu_eff + 5);
  const double chi_n = std::sqrt(double(n)) * (1 - 1.0 / (4 * n) + 1.0 / (21.0 * n * n));

  const Genes& start = table1_chromosome(3);
  auto state_with_path = [&](const Eigen::VectorXd& p_sigma) {
    nlohmann::json state = {{"sigma", 3.0}, {"p_c", std::vector<double>(n, 0.0)}};
    state["mean"] = std::vector<double>(start.begin(), start.end());
    state["p_sigma"] = std::vector<double>(p_sigma.data(), p_sigma.data() + n);
    std::vector<double> upper;
    for (int i = 0; i < n; ++i) {
      for (int j = i; j < n; ++j) upper.push_back(i == j ? 1.0 : 0.0);
    }
    state["C_upper"] = upper;
    return state;
  };
  // The first update's samples, ranked by their index (fitness descending).
  CmaEs probe(CmaesConfig{}, 6, table1_chromosomes());
  probe.restore(0, {}, {}, state_with_path(Eigen::VectorXd::Zero(n)));
  const Proposal p = probe.ask();
  Eigen::VectorXd y_w = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < 7; ++i) {
    for (int g = 0; g < n; ++g) y_w[g] += w[i] * (p.population[i][g] - start[g]) / 3.0;
  }
  // p_sigma' = (1 - c_sigma) p_sigma + sqrt(c_sigma (2 - c_sigma) mu_eff) y_w (C = I),
  // with the old path along y_w, sized so that ||p_sigma'|| gives the ratio 1.6.
  const double kick = std::sqrt(c_sigma * (2 - c_sigma) * mu_eff) * y_w.norm();
  const double target = 1.6 * chi_n * std::sqrt(1 - std::pow(1 - c_sigma, 2));
  const Eigen::VectorXd old_path = (target - kick) / (1 - c_sigma) * y_w.normalized();

  CmaEs cma(CmaesConfig{}, 6, table1_chromosomes());
  cma.restore(0, {}, {}, state_with_path(old_path));
  ASSERT_EQ(cma.ask().population, p.population);
  std::vector<double> fitness;
  for (int i = 0; i < 14; ++i) fitness.push_back(14.0 - i);
  cma.tell(fitness);
  const nlohmann::json after = cma.save_state();
  Eigen::VectorXd p_sigma(n);
  for (int g = 0; g < n; ++g) p_sigma[g] = after["p_sigma"][g].get<double>();
  EXPECT_NEAR(p_sigma.norm(), target, 1e-9 * target);
  for (int g = 0; g < n; ++g) EXPECT_EQ(after["p_c"][g].get<double>(), 0.0) << "gene " << g;
}

// IPOP restarts on stagnation alone: the other two triggers off.
CmaesConfig restarting_on_stall(int restarts, int stall) {
  CmaesConfig config;
  config.restarts = restarts;
  config.restart_stall = stall;
  config.restart_tolx = 0;
  config.restart_condition = 1e300;
  return config;
}

// Tells `cma` one generation's fitness, each individual's `score(genes)`,
// and returns the population it was told about.
std::vector<Genes> run_generation(CmaEs& cma, const std::function<double(const Genes&)>& score) {
  Proposal p = cma.ask();
  std::vector<double> fitness;
  for (const Genes& genes : p.population) fitness.push_back(score(genes));
  cma.tell(fitness);
  return p.population;
}

// The upper triangle of C = diag(first, 1, ..., 1), as the state holds it.
std::vector<double> upper_triangle_of_diagonal(double first) {
  std::vector<double> upper;
  for (int i = 0; i < kGeneCount; ++i) {
    for (int j = i; j < kGeneCount; ++j) upper.push_back(i != j ? 0.0 : i == 0 ? first : 1.0);
  }
  return upper;
}

// Table 1's chromosome 2 scores 9, everything else 0: after generation 0
// the best never improves.
double table_one_best_is_two(const Genes& genes) { return genes == table1_chromosome(2) ? 9 : 0; }

TEST(CmaEs, AStalledSearchRestartsFromTheBestSoFarWithTwiceThePopulation) {
  CmaEs cma(restarting_on_stall(2, 2), 5, table1_chromosomes());
  std::vector<int> sizes, restarts;
  for (int g = 0; g < 9; ++g) {
    sizes.push_back(static_cast<int>(run_generation(cma, table_one_best_is_two).size()));
    restarts.push_back(cma.restart());
    if (g == 3) {
      // Generation 3 began the first restart: it samples around the best so far.
      EXPECT_EQ(cma.save_state()["first_generation"], 3);
    }
  }
  // Two generations without a better best end a search; the second restart
  // is the last, and its search runs on.
  EXPECT_EQ(sizes, (std::vector<int>{10, 14, 14, 28, 28, 56, 56, 56, 56}));
  EXPECT_EQ(restarts, (std::vector<int>{0, 0, 0, 1, 1, 2, 2, 2, 2}));
  const nlohmann::json state = cma.save_state();
  EXPECT_EQ(state["restart"], 2);
  EXPECT_EQ(state["population"], 56);
  EXPECT_EQ(state["best"], 9.0);
  const Genes& best = table1_chromosome(2);
  EXPECT_EQ(state["best_genes"].get<std::vector<double>>(),
            std::vector<double>(best.begin(), best.end()));
}

TEST(CmaEs, ARestartSetsTheMeanSigmaAndCovarianceAfresh) {
  CmaesConfig config = restarting_on_stall(1, 1);
  config.population_factor = 1.5;
  CmaEs cma(config, 5, table1_chromosomes());
  run_generation(cma, table_one_best_is_two);
  // Generation 1's first sample is the best so far; generation 2 improves on nothing.
  const Proposal p1 = cma.ask();
  std::vector<double> fitness(p1.population.size(), 0.0);
  fitness[0] = 10;
  cma.tell(fitness);
  run_generation(cma, table_one_best_is_two);
  EXPECT_NE(cma.save_state()["sigma"], config.sigma);  // the first search moved it
  run_generation(cma, table_one_best_is_two);          // generation 3: the restart's first
  EXPECT_EQ(cma.restart(), 1);
  EXPECT_EQ(cma.population(), 21);  // 14 * 1.5
  // Its state equals that of a search restored as starting afresh at
  // generation 3, from the best so far, with the grown population.
  nlohmann::json start = cma.save_state();
  start["mean"] = std::vector<double>(p1.population[0].begin(), p1.population[0].end());
  start["sigma"] = config.sigma;
  start["C_upper"] = upper_triangle_of_diagonal(1);
  start["p_sigma"] = start["p_c"] = std::vector<double>(kGeneCount, 0.0);
  start["first_generation"] = 3;
  start["stalled"] = 0;
  CmaEs fresh(config, 5, table1_chromosomes());
  fresh.restore(2, {}, {}, start);
  run_generation(fresh, table_one_best_is_two);
  EXPECT_EQ(fresh.save_state(), cma.save_state());
}

// The state a search in the middle of a run would save, with the fields of
// `changes` in place of its own.
nlohmann::json state_with(const CmaesConfig& config, const nlohmann::json& changes) {
  CmaEs cma(config, 5, table1_chromosomes());
  for (int g = 0; g < 3; ++g) run_generation(cma, [](const Genes& genes) { return genes[4]; });
  nlohmann::json state = cma.save_state();
  state.update(changes);
  return state;
}

TEST(CmaEs, ACollapsedStepOrADegenerateCovarianceRestarts) {
  CmaesConfig config;
  config.restarts = 1;
  // With C = I, sigma 2.9e-12 is under 1e-12 of the initial 3, 3.1e-12 over.
  for (const auto& [sigma, restarts] : {std::pair{2.9e-12, 1}, std::pair{3.1e-12, 0}}) {
    CmaEs cma(config, 5, table1_chromosomes());
    cma.restore(2, {}, {},
                state_with(config, {{"sigma", sigma}, {"C_upper", upper_triangle_of_diagonal(1)}}));
    cma.ask();
    EXPECT_EQ(cma.restart(), restarts) << "sigma " << sigma;
  }
  // C = diag(c, 1, ..., 1): its condition number is c.
  for (const auto& [c, restarts] : {std::pair{1.1e14, 1}, std::pair{0.9e14, 0}}) {
    CmaEs cma(config, 5, table1_chromosomes());
    cma.restore(2, {}, {}, state_with(config, {{"C_upper", upper_triangle_of_diagonal(c)}}));
    cma.ask();
    EXPECT_EQ(cma.restart(), restarts) << "condition " << c;
  }
}

TEST(CmaEs, AStateSavedInTheSecondRestartRestoresTheSameGenerations) {
  const CmaesConfig config = restarting_on_stall(3, 2);
  // In whole steps, so that some generations improve on the best and some do not.
  const auto score = [](const Genes& genes) { return std::floor(genes[5] - std::abs(genes[7])); };
  CmaEs whole(config, 8, table1_chromosomes());
  std::optional<nlohmann::json> saved;
  int saved_after = 0;
  for (int g = 0; g < 60 && !saved; ++g) {
    run_generation(whole, score);
    // After the second restart's first generation, before its last.
    if (whole.restart() == 2 && whole.save_state()["first_generation"].get<int>() < g) {
      saved = nlohmann::json::parse(whole.save_state().dump());  // through text, as stored
      saved_after = g;
    }
  }
  ASSERT_TRUE(saved) << "no second restart in 60 generations";
  CmaEs resumed(config, 8, table1_chromosomes());
  resumed.restore(saved_after, {}, {}, *saved);
  std::vector<int> restarts;
  for (int g = saved_after + 1; g < saved_after + 12; ++g) {
    EXPECT_EQ(run_generation(resumed, score), run_generation(whole, score)) << "generation " << g;
    EXPECT_EQ(resumed.save_state(), whole.save_state());
    restarts.push_back(whole.restart());
  }
  EXPECT_EQ(restarts.back(), 3) << "the third restart was not among the generations compared";
}

TEST(CmaEs, RestartsThatNeverTriggerChangeNothing) {
  CmaesConfig config = restarting_on_stall(5, kMaxGenerations);
  CmaEs with(config, 3, table1_chromosomes()), without(CmaesConfig{}, 3, table1_chromosomes());
  const auto score = [](const Genes& genes) { return genes[1] - std::abs(genes[20]); };
  for (int g = 0; g < 12; ++g)
    EXPECT_EQ(run_generation(with, score), run_generation(without, score));
  EXPECT_EQ(with.restart(), 0);
}

TEST(CmaEs, ImprovesOnTheBestTableOneChromosome) {
  Job job;
  job.optimizer = OptimizerKind::cmaes;
  job.stop.max_generations = 25;
  Problem problem = make_problem(job);
  std::unique_ptr<Optimizer> optimizer = make_optimizer(job);
  ThreadPoolEvaluator evaluator(problem, 2);
  Trainer trainer(*optimizer, evaluator, problem, job.stop);
  struct First : GenerationObserver {
    double initial_best = 0;
    void on_generation(const GenerationRecord& r) override {
      if (r.generation == 0) initial_best = r.best;
    }
  } first;
  GenerationObserver* observers[] = {&first};
  std::atomic<bool> interrupt{false};
  trainer.run(observers, interrupt);
  EXPECT_GT(*trainer.best_so_far(), first.initial_best + 5);
}

}  // namespace
}  // namespace deburr
