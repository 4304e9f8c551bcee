// Training on drawn workpieces: one generation of population 30 on 32
// workpieces of the default generator (every pair one pass, one batch in the
// lanes) on 1 and 2 threads, against which docs/BENCHMARKS.md gives the
// 2-thread efficiency; and drawing those 32 workpieces and making their
// models, the cost a fresh training set adds, against one such generation.
#include <benchmark/benchmark.h>

#include "generation_one.hpp"
#include "optimizer/job.hpp"
#include "optimizer/workpiece_generator.hpp"

namespace deburr {
namespace {

constexpr int kWorkpieces = 32;
constexpr int kPopulation = 30;

// A job whose cases are the first kWorkpieces of the default generator's seed 1.
Job drawn_job() {
  Job job;
  job.cases.clear();
  const GeneratorConfig config;
  for (WorkpieceSpec& spec : generate_workpieces(config, 1, kWorkpieces, job.settings)) {
    job.cases.push_back({spec.name, spec.profile_csv, spec.settings, spec.name});
  }
  return job;
}

void BM_DrawnGeneration(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const Problem problem = make_problem(drawn_job());
  // Generation 1's children of the paper's ES, as the single-case benchmarks use.
  const std::vector<Genes> batch = generation_one(make_problem(Job{}), kPopulation);
  ThreadPoolEvaluator evaluator(problem, threads);
  std::vector<EvaluationResult> results(batch.size() * problem.cases.size());
  for (auto _ : state) evaluator.evaluate(batch, results);
  state.counters["passes"] = static_cast<double>(results.size());
  state.counters["passes_per_s"] = benchmark::Counter(
      static_cast<double>(results.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DrawnGeneration)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_DrawWorkpieces(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(make_problem(drawn_job()));
}
BENCHMARK(BM_DrawWorkpieces)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace deburr
