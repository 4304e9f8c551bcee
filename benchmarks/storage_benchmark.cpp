// Storage speed: committing one generation (population 1, 10, 100, 1000, one
// case) on its own, a group of generations in one commit, as a training
// run's writer does, and what a run costs besides its generations.
#include <benchmark/benchmark.h>

#include "storage/run_recorder.hpp"
#include "storage/run_store.hpp"
#include "temporary_database.hpp"

namespace deburr {
namespace {

StoredGeneration synthetic_generation(int population) {
  StoredGeneration generation;
  for (int i = 0; i < population; ++i) {
    StoredIndividual& individual = generation.individuals.emplace_back();
    individual.idx = i;
    individual.genes = table1_chromosome(i % kTable1Count);
    for (double& g : individual.genes) g += 0.123456789 * i;
    if (i == 0) individual.carried_from = 0;
    EvaluationResult r;
    r.score = 20 + 0.01 * i;
    r.count = 550;
    individual.results.push_back(r);
    individual.fitness = r.score;
  }
  generation.evaluated = population - 1;
  generation.best = 20 + 0.01 * (population - 1);
  generation.best_index = population - 1;
  generation.mean = 20 + 0.005 * (population - 1);
  generation.optimizer_state = nlohmann::json::object();
  return generation;
}

void BM_StoreGeneration(benchmark::State& state) {
  const TemporaryDatabase file("deburr-bench-store.db");
  const std::string& path = file.path();
  Database db(path, Database::Access::write);
  RunStore store(db);
  const Lease lease = new_lease({});
  const std::int64_t run =
      store.create_run({"bench", "es", "line", 1, "", "{}", {"case1"}, "bench", 1}, lease);
  StoredGeneration generation = synthetic_generation(static_cast<int>(state.range(0)));
  std::optional<CommitTime> previous;
  for (auto _ : state) {
    store.write_generations(run, {&generation, 1}, previous, lease);
    previous = CommitTime{generation.gen, generation.gen, 1e-3};
    ++generation.gen;
  }
  state.counters["individuals_per_s"] = benchmark::Counter(
      static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}

// Committing G generations of N in one transaction, as a run's writer does
// with the generations of one commit interval.
void BM_StoreGroup(benchmark::State& state) {
  const TemporaryDatabase file("deburr-bench-group.db");
  Database db(file.path(), Database::Access::write);
  RunStore store(db);
  const Lease lease = new_lease({});
  const std::int64_t run =
      store.create_run({"bench", "es", "line", 1, "", "{}", {"case1"}, "bench", 1}, lease);
  std::vector<StoredGeneration> group(static_cast<std::size_t>(state.range(0)),
                                      synthetic_generation(static_cast<int>(state.range(1))));
  int next = 0;
  std::optional<CommitTime> previous;
  for (auto _ : state) {
    for (StoredGeneration& generation : group) generation.gen = next++;
    store.write_generations(run, group, previous, lease);
    previous = CommitTime{group.front().gen, group.back().gen, 1e-3};
  }
  state.counters["generations_per_s"] = benchmark::Counter(
      static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_StoreGroup)
    ->ArgNames({"generations", "population"})
    ->ArgsProduct({{10, 50}, {10}})
    ->Unit(benchmark::kMicrosecond);

// What a training run's storing costs besides its generations, in a new
// file: creating the file and its schema, the run, the writer's connection,
// the run's end, closing (the checkpoint of the log into the file).
void BM_NewResultsFile(benchmark::State& state) {
  const TemporaryDatabase file("deburr-bench-new.db");
  for (auto _ : state) {
    file.remove();
    Database db(file.path(), Database::Access::write);
    RunStore store(db);
    const Lease lease = new_lease({});
    const std::int64_t run =
        store.create_run({"bench", "es", "line", 1, "", "{}", {"case1"}, "bench", 1}, lease);
    RunRecorder recorder(file.path(), run, lease);
    recorder.finish();
    store.set_status(run, RunStatus::finished, "max_generations", lease);
  }
}
BENCHMARK(BM_NewResultsFile)->Unit(benchmark::kMicrosecond);

// What `deburr resume` does before it trains: open the file, find the run,
// read its generation history and load the last generation in full (a run of
// 101 generations of 10).
void BM_OpenRunForResume(benchmark::State& state) {
  const TemporaryDatabase file("deburr-bench-resume.db");
  const std::string& path = file.path();
  {
    Database db(path, Database::Access::write);
    RunStore store(db);
    const Lease lease = new_lease({});
    const std::int64_t run =
        store.create_run({"bench", "es", "line", 1, "", "{}", {"case1"}, "bench", 1}, lease);
    std::vector<StoredGeneration> generations(101, synthetic_generation(10));
    for (int g = 0; g <= 100; ++g) generations[g].gen = g;
    store.write_generations(run, generations, std::nullopt, lease);
  }
  for (auto _ : state) {
    Database db(path, Database::Access::write);
    RunStore store(db);
    const RunInfo info = store.find_run("1");
    const std::vector<GenerationSummary> history = store.generations(info.id);
    benchmark::DoNotOptimize(store.load_generation(info.id, history.back().gen, 1));
  }
}
BENCHMARK(BM_OpenRunForResume)->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_StoreGeneration)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace deburr
