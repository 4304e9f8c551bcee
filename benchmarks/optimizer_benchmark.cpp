// The evaluation side of training: rule inference per control step, and one
// generation of the paper's ES evaluated at population 10, 100 and 1000 on
// 1 and 2 threads, one pass or kLanes passes at a time per thread, under
// either objective.
#include <benchmark/benchmark.h>

#include "core/rule_base.hpp"
#include "generation_one.hpp"
#include "optimizer/job.hpp"

namespace deburr {
namespace {

// A control step's rule inference: the eight tables' deltas.
void BM_ControlStep(benchmark::State& state) {
  const Settings settings;
  const RuleBase rules(settings);
  const Genes& genes = table1_chromosome(0);
  double e1 = -1e-3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rules.deltas(genes, e1, 0.02, 0.015));
    e1 = e1 > 4e-3 ? -1e-3 : e1 + 1.3e-5;  // sweep the regions and ramps
  }
}
BENCHMARK(BM_ControlStep);

// One real generation (its children) at a population, threads, passes per
// thread (1: one at a time, the scalar path) and objective (0: line, 1:
// paper).
void BM_Generation(benchmark::State& state) {
  const int population = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const int lanes = static_cast<int>(state.range(2));
  Job job;
  if (state.range(3) == 1) job.settings.objective = Objective::paper;
  const Problem problem = make_problem(job);
  const std::vector<Genes> batch = generation_one(problem, population);
  ThreadPoolEvaluator evaluator(problem, threads, nullptr, lanes);
  std::vector<EvaluationResult> results(batch.size());
  for (auto _ : state) evaluator.evaluate(batch, results);
  state.counters["evaluations"] = static_cast<double>(batch.size());
  state.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(batch.size()),
                                                     benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Generation)
    ->ArgNames({"population", "threads", "lanes", "paper"})
    ->ArgsProduct({{10, 100, 1000}, {1, 2}, {1, kLanes}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace deburr
