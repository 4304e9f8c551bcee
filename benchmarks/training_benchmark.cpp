// What storing costs a training run on 2 threads: the paper's job (case1,
// population 10, 100 generations) and one of population 100 (10 generations),
// each with every generation committed to a results database and with no
// observer at all. The difference of the two wall times is storage's cost.
#include <benchmark/benchmark.h>

#include "optimizer/training.hpp"
#include "storage/run_recorder.hpp"
#include "temporary_database.hpp"

namespace deburr {
namespace {

void BM_Training(benchmark::State& state) {
  const bool store = state.range(0) == 1;
  Job job;
  job.es.population = static_cast<int>(state.range(1));
  job.stop.max_generations = 1000 / job.es.population;
  const Problem problem = make_problem(job);
  const TemporaryDatabase file("deburr-bench-train.db");
  const std::string& path = file.path();
  double store_seconds = 0;
  for (auto _ : state) {
    file.remove();
    std::unique_ptr<Optimizer> optimizer = make_optimizer(job);
    ThreadPoolEvaluator evaluator(problem, 2);
    Trainer trainer(*optimizer, evaluator, problem, job.stop);
    std::atomic<bool> interrupt{false};
    if (store) {
      Database db(path, Database::Access::write);
      RunStore runs(db);
      const Lease lease = new_lease({});
      RunRecorder recorder(
          path,
          runs.create_run({"bench", "es", "line", job.seed, "", "{}", {"case1"}, "bench", 2},
                          lease),
          lease);
      GenerationObserver* observers[] = {&recorder};
      trainer.run(observers, interrupt);
      recorder.finish();
      store_seconds += recorder.store_seconds();
    } else {
      trainer.run({}, interrupt);
    }
  }
  state.counters["writer_s"] =
      benchmark::Counter(store_seconds, benchmark::Counter::kAvgIterations);
}

BENCHMARK(BM_Training)
    ->ArgNames({"store", "population"})
    ->ArgsProduct({{0, 1}, {10, 100}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace deburr
