// The reference ES run of golden/reference-results.json, through the same
// Trainer the CLI uses.
#include <gtest/gtest.h>

#include <cmath>

#include "optimizer/job.hpp"
#include "optimizer/training.hpp"
#include "support/shared_files.hpp"

namespace deburr {
namespace {

struct Collector : GenerationObserver {
  std::vector<GenerationRecord> records;
  void on_generation(const GenerationRecord& r) override { records.push_back(r); }
};

// Half a unit in the last of `digits` significant digits, plus a hair.
double printed(double value, int digits) {
  if (value == 0) return 1e-15;
  return 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(value))) - digits + 1) +
         1e-12 * std::abs(value);
}

TEST(EsGolden, ReferenceRunEveryGenerationAndTheFinalBest) {
  std::optional<nlohmann::json> golden = test::golden_results();
  if (!golden) GTEST_SKIP() << "no ../shared/golden/reference-results.json";
  const nlohmann::json& es = (*golden)["es"];
  Job job;
  job.cases = {{es["case"].get<std::string>(), ""}};
  job.seed = es["seed"].get<std::uint64_t>();
  job.es.population = es["population"].get<int>();
  job.es.elite = es["elite"].get<int>();
  job.stop.max_generations = es["max_generations"].get<int>();
  Problem problem = make_problem(job);
  std::unique_ptr<Optimizer> optimizer = make_optimizer(job);
  ThreadPoolEvaluator evaluator(problem, 2);
  Trainer trainer(*optimizer, evaluator, problem, job.stop);
  Collector collector;
  GenerationObserver* observers[] = {&collector};
  std::atomic<bool> interrupt{false};
  EXPECT_EQ(trainer.run(observers, interrupt), StopReason::max_generations);

  const nlohmann::json& generations = es["per_generation"];
  ASSERT_EQ(collector.records.size(), generations.size());
  for (std::size_t g = 0; g < generations.size(); ++g) {
    const GenerationRecord& r = collector.records[g];
    EXPECT_EQ(r.generation, generations[g]["gen"].get<int>());
    EXPECT_EQ(r.evaluations, generations[g]["evaluations"].get<long>()) << "generation " << g;
    double best = generations[g]["best"], mean = generations[g]["mean"];
    EXPECT_NEAR(r.best, best, printed(best, 8)) << "generation " << g;
    EXPECT_NEAR(r.mean, mean, printed(mean, 8)) << "generation " << g;
  }
  const GenerationRecord& first = collector.records.front();
  const GenerationRecord& last = collector.records.back();
  double initial_best = es["initial_best"], final_best = es["final_best"];
  EXPECT_NEAR(first.best, initial_best, printed(initial_best, 10));
  EXPECT_NEAR(*trainer.best_so_far(), final_best, printed(final_best, 10));
  EXPECT_EQ(last.evaluations, es["evaluations"].get<long>());
  const Genes& best_genes = last.population[last.best_index];
  for (int i = 0; i < kGeneCount; ++i) {
    double expected = es["best_genes"][i];
    EXPECT_NEAR(best_genes[i], expected, printed(expected, 6)) << "gene " << i;
  }
}

}  // namespace
}  // namespace deburr
