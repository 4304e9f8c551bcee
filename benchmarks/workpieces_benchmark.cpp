// Training on drawn workpieces: one generation of population 30 on 32
// workpieces of the default generator (every pair one pass, one batch in the
// lanes) on 1 and 2 threads, against which docs/BENCHMARKS.md gives the
// 2-thread efficiency; and drawing those 32 workpieces and making their
// models, the cost a fresh training set adds, against one such generation;
// and a generation's validation, its top 3 on 16 or 32 other drawn
// workpieces, against one such generation too.
#include <benchmark/benchmark.h>

#include "generation_one.hpp"
#include "optimizer/job.hpp"
#include "optimizer/workpiece_generator.hpp"

namespace deburr {
namespace {

constexpr int kWorkpieces = 32;
constexpr int kPopulation = 30;

constexpr int kValidationTopK = 3;

// A job whose cases are the first `count` workpieces of the default generator's `seed`.
Job drawn_job(std::uint64_t seed = 1, int count = kWorkpieces) {
  Job job;
  job.cases.clear();
  const GeneratorConfig config;
  for (WorkpieceSpec& spec : generate_workpieces(config, seed, count, job.settings)) {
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

// What a generation's validation adds on two threads: its top k (the
// default validation_top_k; three of the children the generation benchmark
// scores stand for them) on a validation set of seed 2, every pair one pass,
// one batch, as the Trainer scores them.
void BM_ValidateTopK(benchmark::State& state) {
  const Problem validation = make_problem(drawn_job(2, static_cast<int>(state.range(0))));
  std::vector<Genes> top = generation_one(make_problem(Job{}), kPopulation);
  top.resize(kValidationTopK);
  ThreadPoolEvaluator evaluator(validation, 2);
  std::vector<EvaluationResult> results(top.size() * validation.cases.size());
  for (auto _ : state) evaluator.evaluate(top, results);
  state.counters["passes"] = static_cast<double>(results.size());
}
BENCHMARK(BM_ValidateTopK)
    ->ArgName("workpieces")
    ->Arg(16)
    ->Arg(32)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace deburr
