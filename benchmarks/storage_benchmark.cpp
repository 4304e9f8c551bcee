// Storage speed: committing one generation (population 1, 10, 100, 1000, one
// case) on its own, a group of generations in one commit, as a training
// run's writer does, and what a run costs besides its generations.
#include <benchmark/benchmark.h>

#include "optimizer/generation_record.hpp"
#include "storage/run_recorder.hpp"
#include "storage/run_store.hpp"
#include "temporary_database.hpp"

namespace deburr {
namespace {

GenerationRecord synthetic_generation(int population) {
  GenerationRecord record;
  for (int i = 0; i < population; ++i) {
    Genes genes = table1_chromosome(i % kTable1Count);
    for (double& g : genes) g += 0.123456789 * i;
    record.population.push_back(genes);
    record.carried_from.push_back(i == 0 ? 0 : -1);
    EvaluationResult r;
    r.score = 20 + 0.01 * i;
    r.count = 550;
    record.results.push_back(r);
    record.fitness.push_back(r.score);
  }
  record.evaluated = population - 1;
  summarise_fitness(record);
  record.optimizer_state = nlohmann::json::object();
  return record;
}

void BM_StoreGeneration(benchmark::State& state) {
  const TemporaryDatabase file("deburr-bench-store.db");
  const std::string& path = file.path();
  Database db(path, Database::Access::write);
  RunStore store(db);
  const Lease lease = new_lease({});
  const std::int64_t run =
      store.create_run({"bench", "es", "line", 1, "", "{}", {"case1"}, "bench", 1}, lease);
  GenerationRecord record = synthetic_generation(static_cast<int>(state.range(0)));
  std::optional<CommitTime> previous;
  for (auto _ : state) {
    store.write_generations(run, {&record, 1}, previous, lease);
    previous = CommitTime{record.generation, record.generation, 1e-3};
    ++record.generation;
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
  std::vector<GenerationRecord> group(static_cast<std::size_t>(state.range(0)),
                                      synthetic_generation(static_cast<int>(state.range(1))));
  int next = 0;
  std::optional<CommitTime> previous;
  for (auto _ : state) {
    for (GenerationRecord& record : group) record.generation = next++;
    store.write_generations(run, group, previous, lease);
    previous = CommitTime{group.front().generation, group.back().generation, 1e-3};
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
    std::vector<GenerationRecord> records(101, synthetic_generation(10));
    for (int g = 0; g <= 100; ++g) records[g].generation = g;
    store.write_generations(run, records, std::nullopt, lease);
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
