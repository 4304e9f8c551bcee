#include "optimizer/cma_es.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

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
