// What storing costs a training run: the paper's job (case1, population 10,
// 100 generations) on 2 threads, with every generation committed to a results
// database, and with no observer at all.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "optimizer/training.hpp"
#include "storage/run_recorder.hpp"

namespace deburr {
namespace {

void BM_PaperJob(benchmark::State& state) {
  const bool store = state.range(0) == 1;
  const Job job;
  const Problem problem = make_problem(job);
  const std::string path =
      (std::filesystem::temp_directory_path() / "deburr-bench-train.db").string();
  double store_seconds = 0;
  for (auto _ : state) {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
    std::unique_ptr<Optimizer> optimizer = make_optimizer(job);
    ThreadPoolEvaluator evaluator(problem, 2);
    Trainer trainer(*optimizer, evaluator, problem, job.stop);
    std::atomic<bool> interrupt{false};
    if (store) {
      Database db(path, Database::Access::write);
      RunStore runs(db);
      RunRecorder recorder(
          runs, runs.create_run({"bench", "es", job.seed, "", "{}", {"case1"}, "bench", 2}));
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
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
}

BENCHMARK(BM_PaperJob)
    ->ArgName("store")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace deburr
