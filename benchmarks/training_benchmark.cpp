// What storing costs a training run on 2 threads: the paper's job (case1,
// population 10, 100 generations) and one of population 100 (10 generations),
// each run twice back to back, once with every generation stored in a new
// results file and once with no observer at all. The difference of the two
// wall times is storage's cost. Each iteration is one such pair, the order
// alternating, so that a slow spell of this shared machine, which changes a
// run's time by more than storing does, falls on both runs of a pair alike.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "optimizer/training.hpp"
#include "storage/run_recorder.hpp"
#include "temporary_database.hpp"

namespace deburr {
namespace {

using Clock = std::chrono::steady_clock;

struct TrainingRun {
  double seconds = 0;
  double writer_seconds = 0;  // the writer thread's time in its commits
};

TrainingRun train_once(const Job& job, const Problem& problem, const TemporaryDatabase* file) {
  const auto start = Clock::now();
  std::unique_ptr<Optimizer> optimizer = make_optimizer(job);
  ThreadPoolEvaluator evaluator(problem, 2);
  Trainer trainer(*optimizer, evaluator, problem, job.stop);
  std::atomic<bool> interrupt{false};
  TrainingRun run;
  if (file) {
    Database db(file->path(), Database::Access::write);
    RunStore runs(db);
    const Lease lease = new_lease({});
    RunRecorder recorder(
        file->path(),
        runs.create_run({"bench", "es", "line", job.seed, "", "{}", {"case1"}, "bench", 2}, lease),
        lease);
    GenerationObserver* observers[] = {&recorder};
    trainer.run(observers, interrupt);
    recorder.finish();
    run.writer_seconds = recorder.store_seconds();
  } else {
    trainer.run({}, interrupt);
  }
  run.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return run;
}

void BM_StorageShare(benchmark::State& state) {
  Job job;
  job.es.population = static_cast<int>(state.range(0));
  job.stop.max_generations = 1000 / job.es.population;
  const Problem problem = make_problem(job);
  const TemporaryDatabase file("deburr-bench-train.db");
  std::vector<double> shares;
  double bare = 0, stored = 0, writer = 0;
  for (auto _ : state) {
    file.remove();
    const bool stored_first = shares.size() % 2 == 1;
    TrainingRun first = train_once(job, problem, stored_first ? &file : nullptr);
    TrainingRun second = train_once(job, problem, stored_first ? nullptr : &file);
    if (stored_first) std::swap(first, second);
    state.SetIterationTime(first.seconds + second.seconds);
    shares.push_back((second.seconds - first.seconds) / first.seconds);
    bare += first.seconds;
    stored += second.seconds;
    writer += second.writer_seconds;
  }
  // The median pair: one disturbed run moves it least.
  std::nth_element(shares.begin(), shares.begin() + shares.size() / 2, shares.end());
  const double n = static_cast<double>(state.iterations());
  state.counters["share_pct"] = 100 * shares[shares.size() / 2];
  state.counters["bare_ms"] = 1e3 * bare / n;
  state.counters["stored_ms"] = 1e3 * stored / n;
  state.counters["writer_ms"] = 1e3 * writer / n;
}

BENCHMARK(BM_StorageShare)
    ->ArgName("population")
    ->Arg(10)
    ->Arg(100)
    ->Iterations(6)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();

}  // namespace
}  // namespace deburr
