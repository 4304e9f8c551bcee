// Whole training jobs in memory, with no observer: the paper's job (case1,
// population 10, 100 generations) and one of population 100 (10
// generations), on 1 and 2 threads, one pass at a time per thread (the
// scalar path) or kLanes side by side, under either objective.
#include <benchmark/benchmark.h>

#include "optimizer/training.hpp"

namespace deburr {
namespace {

void BM_Job(benchmark::State& state) {
  Job job;
  job.es.population = static_cast<int>(state.range(0));
  job.stop.max_generations = 1000 / job.es.population;
  if (state.range(3) == 1) job.settings.objective = Objective::paper;
  const Problem problem = make_problem(job);
  for (auto _ : state) {
    std::unique_ptr<Optimizer> optimizer = make_optimizer(job);
    ThreadPoolEvaluator evaluator(problem, static_cast<int>(state.range(1)), nullptr,
                                  static_cast<int>(state.range(2)));
    Trainer trainer(*optimizer, evaluator, problem, job.stop);
    std::atomic<bool> interrupt{false};
    trainer.run({}, interrupt);
  }
}

BENCHMARK(BM_Job)
    ->ArgNames({"population", "threads", "lanes", "paper"})
    ->ArgsProduct({{10, 100}, {1, 2}, {1, kLanes}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace deburr
