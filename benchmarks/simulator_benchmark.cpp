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

// Cost against the amount of simulation: the line length L (in mm; the pass
// takes proportionally more control periods) and the physics steps per
// control period (Tc / dt). A linear simulator keeps ns per step constant.
void BM_EvaluateSweep(benchmark::State& state) {
  Settings settings;
  settings.L = static_cast<double>(state.range(0)) * 1e-3;
  settings.dt = settings.Tc / static_cast<double>(state.range(1));
  settings.max_count = 100000;
  const Model model(settings);
  const Case c = make_builtin_case("case1", settings);
  Workspace ws;
  EvaluationResult result;
  for (auto _ : state) {
    result = evaluate(model, table1_chromosome(0), c, ws);
    benchmark::DoNotOptimize(result);
  }
  const double steps = static_cast<double>(result.count) * model.steps_per_control();
  state.counters["physics_steps"] = steps;
  state.counters["steps_per_s"] =
      benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate);
  if (result.failed()) state.SkipWithError("the pass failed");
}
BENCHMARK(BM_EvaluateSweep)
    ->ArgNames({"L_mm", "steps_per_period"})
    ->Args({25, 100})
    ->Args({50, 100})
    ->Args({100, 100})
    ->Args({200, 100})
    ->Args({50, 200})
    ->Args({50, 400})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace deburr
