// The reference ES runs of golden/reference-results.json (one case and
// several, fitness mean and min, populations above 10 with several elites,
// a measured profile, both objectives), through the same Trainer the CLI uses.
#include <gtest/gtest.h>

#include "optimizer/job.hpp"
#include "optimizer/training.hpp"
#include "support/collector.hpp"
#include "support/golden.hpp"
#include "support/test_data.hpp"

namespace deburr {
namespace {

using test::Collector;

// The job of a reference run: its cases and seed, and its "name=value" list,
// which holds job keys (population, elite, max_generations, aggregate) as
// well as model settings.
Job reference_job(const nlohmann::json& run) {
  Job job;
  job.cases.clear();
  for (const auto& name : run["cases"]) {
    job.cases.push_back(case_spec(name.get<std::string>(), test::data_path("golden")));
  }
  job.seed = run["seed"].get<std::uint64_t>();
  for (const auto& item : run["set"]) {
    const std::string assignment = item.get<std::string>();
    const std::string key = assignment.substr(0, assignment.find('='));
    const std::string value = assignment.substr(assignment.find('=') + 1);
    if (key == "population") {
      job.es.population = std::stoi(value);
    } else if (key == "elite") {
      job.es.elite = std::stoi(value);
    } else if (key == "max_generations") {
      job.stop.max_generations = std::stoi(value);
    } else if (key == "aggregate") {
      job.fitness = value == "min" ? Aggregation::min : Aggregation::mean;
    } else {
      apply_assignment(job.settings, assignment);
    }
  }
  job.validate();
  return job;
}

class EsGolden : public ::testing::TestWithParam<std::string> {};

TEST_P(EsGolden, EveryGenerationAndTheFinalBest) {
  const nlohmann::json golden = test::golden_results();
  const auto found = std::find_if(golden["es_runs"].begin(), golden["es_runs"].end(),
                                  [&](const auto& run) { return run["id"] == GetParam(); });
  ASSERT_NE(found, golden["es_runs"].end());
  const nlohmann::json& run = *found;
  const Job job = reference_job(run);
  const Problem problem = make_problem(job);
  std::unique_ptr<Optimizer> optimizer = make_optimizer(job);
  ThreadPoolEvaluator evaluator(problem, 2);
  Trainer trainer(*optimizer, evaluator, problem, job.stop);
  Collector collector;
  GenerationObserver* observers[] = {&collector};
  std::atomic<bool> interrupt{false};
  EXPECT_EQ(trainer.run(observers, interrupt), StopReason::max_generations);

  const nlohmann::json& generations = run["per_generation"];
  ASSERT_EQ(collector.records.size(), generations.size());
  for (std::size_t g = 0; g < generations.size(); ++g) {
    const GenerationRecord& r = collector.records[g];
    const std::string what = "generation " + std::to_string(g);
    EXPECT_EQ(r.generation, generations[g][0].get<int>());
    EXPECT_EQ(r.evaluations, generations[g][1].get<long>()) << what;
    test::expect_printed(r.best, generations[g][2].get<double>(), 8, what + " best");
    test::expect_printed(r.mean, generations[g][3].get<double>(), 8, what + " mean");
  }
  const GenerationRecord& last = collector.records.back();
  test::expect_printed(collector.records.front().best, run["initial_best"].get<double>(), 10,
                       "initial best");
  test::expect_printed(*trainer.best_so_far(), run["final_best"].get<double>(), 10, "final best");
  EXPECT_EQ(last.evaluations, run["evaluations"].get<long>());
  // The best chromosome is the reference's to the last bit.
  const Genes& best_genes = last.population[last.best_index];
  for (int i = 0; i < kGeneCount; ++i) {
    EXPECT_EQ(best_genes[i], run["best_genes"][i].get<double>()) << "gene " << i;
  }
}

// a: paper objective; b: line; c: population 30, 2 elites; d, e: two cases,
// mean and min; f: a measured profile.
INSTANTIATE_TEST_SUITE_P(ReferenceRuns, EsGolden, ::testing::Values("a", "b", "c", "d", "e", "f"));

TEST(EsGoldenData, EveryReferenceRunIsTested) {
  const nlohmann::json golden = test::golden_results();
  std::vector<std::string> ids;
  for (const auto& run : golden["es_runs"]) ids.push_back(run["id"]);
  EXPECT_EQ(ids, (std::vector<std::string>{"a", "b", "c", "d", "e", "f"}));
}

}  // namespace
}  // namespace deburr
