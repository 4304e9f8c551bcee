// Simulator speed: one evaluation of each built-in case, the cost of one
// physics step (the evaluation's time over its physics steps), and the cost
// of scoring a pass under each objective.
#include <benchmark/benchmark.h>

#include "core/score.hpp"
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

// Passes stepped K at a time on one thread (evaluate_lanes): 168 passes of
// Table-1 chromosome 1 on case1 (168 is a multiple of every K but 5, so the
// last round is full). ns per evaluation-step = time / (168 x physics steps).
void BM_Lanes(benchmark::State& state) {
  const int lanes = static_cast<int>(state.range(0));
  const Settings settings;
  const Model model(settings);
  const Case c = make_builtin_case("case1", settings);
  const Genes& genes = table1_chromosome(0);
  constexpr int kPasses = 168;
  std::vector<EvaluationResult> results(kPasses);
  Workspace ws;
  for (auto _ : state) {
    int handed = 0;
    evaluate_lanes(model, lanes, ws, [&](PassTask& task) {
      if (handed == kPasses) return false;
      task = {&genes, &c, &results[handed++]};
      return true;
    });
    benchmark::DoNotOptimize(results.data());
  }
  const double steps = static_cast<double>(results[0].count) * model.steps_per_control() * kPasses;
  state.counters["evaluation_steps"] = steps;
  state.counters["ns_per_step"] = benchmark::Counter(
      steps * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_Lanes)->DenseRange(1, kMaxLanes)->ArgName("lanes")->Unit(benchmark::kMillisecond);

// The score of a finished pass under each objective, on its own: Table-1
// chromosome 1's pass on case1 (558 samples), scored again from its samples.
// `line` sums the position term over the 500 cells of the line twice (final
// and initial surface); `paper` once per sample.
void BM_ScorePass(benchmark::State& state, Objective objective) {
  Settings settings;
  settings.objective = objective;
  const Model model(settings);
  const Case c = make_builtin_case("case1", settings);
  Workspace ws;
  Trace trace;
  const EvaluationResult pass = evaluate(model, table1_chromosome(0), c, ws, &trace);
  std::vector<double> x2, f1, f2;
  for (const TraceRow& row : trace) {
    x2.push_back(row.x2);
    f1.push_back(row.F1);
    f2.push_back(row.F2);
  }
  EvaluationResult result;
  for (auto _ : state) {
    score_pass({x2, f1, f2}, c.surface, ws.surface(), model.grid(), settings, result);
    benchmark::DoNotOptimize(result);
  }
  if (result.score != pass.score) state.SkipWithError("the score differs from the pass's");
}
BENCHMARK_CAPTURE(BM_ScorePass, line, Objective::line)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ScorePass, paper, Objective::paper)->Unit(benchmark::kMicrosecond);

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
