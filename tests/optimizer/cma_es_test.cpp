#include "optimizer/cma_es.hpp"

#include <gtest/gtest.h>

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

TEST(CmaEs, ImprovesOnTheBestTableOneChromosome) {
  Job job;
  job.optimizer = "cmaes";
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
