// Simulator speed: one evaluation of each built-in case, and the cost of one
// physics step (the evaluation's time over its physics steps).
#include <benchmark/benchmark.h>

#include "core/simulator.hpp"

namespace deburr {
namespace {

void BM_Evaluate(benchmark::State& state, const char* case_name) {
  const Settings settings;
  const Model model(settings);
  const Case c = make_builtin_case(case_name, settings);
  const Genes& genes = table1_chromosome(0);
  Workspace ws;
  EvaluationResult result;
  for (auto _ : state) {
    result = evaluate(model, genes, c, ws);
    benchmark::DoNotOptimize(result);
  }
  // Every control instant before the last runs one period of physics steps.
  const double steps = static_cast<double>(result.count) * model.steps_per_control();
  state.counters["physics_steps"] = steps;
  state.counters["steps_per_s"] =
      benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_Evaluate, case1, "case1")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Evaluate, case2, "case2")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Evaluate, case3, "case3")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace deburr
