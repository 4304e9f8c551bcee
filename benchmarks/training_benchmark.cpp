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
#include "service/stored_generations.hpp"
#include "temporary_database.hpp"

namespace deburr {
namespace {

using SteadyClock = std::chrono::steady_clock;

// A run's wall time in its parts [s]. Without storing, only `before` (the
// optimizer and the evaluator made) and `training` are spent.
struct TrainingRun {
  double before = 0;          // storing, also the new file, its schema and the run's row
  double training = 0;        // storing, the writer commits beside it
  double finishing = 0;       // the last group committed
  double closing = 0;         // the connections closed: the checkpoint
  double writer_seconds = 0;  // the writer thread's time in its commits
  double total() const { return before + training + finishing + closing; }
};

// The seconds since `mark`, which moves on to now: one lap of a stopwatch.
double lap(SteadyClock::time_point& mark) {
  const SteadyClock::time_point now = SteadyClock::now();
  const double seconds = std::chrono::duration<double>(now - mark).count();
  mark = now;
  return seconds;
}

TrainingRun train_once(const Job& job, const Problem& problem, const TemporaryDatabase* file) {
  SteadyClock::time_point mark = SteadyClock::now();
  std::unique_ptr<Optimizer> optimizer = make_optimizer(job);
  ThreadPoolEvaluator evaluator(problem, 2);
  Trainer trainer(*optimizer, evaluator, problem, job.stop);
  std::atomic<bool> interrupt{false};
  TrainingRun run;
  if (!file) {
    run.before = lap(mark);
    trainer.run({}, interrupt);
    run.training = lap(mark);
    return run;
  }
  {
    Database db(file->path(), Database::Access::write);
    RunStore runs(db);
    const Lease lease = new_lease({});
    RunRecorder recorder(
        file->path(),
        runs.create_run({"bench", "es", "line", job.seed, "", "{}", {"case1"}, "bench", 2}, lease),
        lease);
    RecordingObserver recording(recorder);
    run.before = lap(mark);
    GenerationObserver* observers[] = {&recording};
    trainer.run(observers, interrupt);
    run.training = lap(mark);
    recorder.finish();
    run.finishing = lap(mark);
    run.writer_seconds = recorder.store_seconds();
  }
  run.closing = lap(mark);
  return run;
}

double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

void BM_StorageShare(benchmark::State& state) {
  Job job;
  job.es.population = static_cast<int>(state.range(0));
  job.stop.max_generations = 1000 / job.es.population;
  const Problem problem = make_problem(job);
  const TemporaryDatabase file("deburr-bench-train.db");
  std::vector<double> shares, bare, stored, before, training, finishing, closing, writer;
  for (auto _ : state) {
    file.remove();
    const bool stored_first = shares.size() % 2 == 1;
    TrainingRun first = train_once(job, problem, stored_first ? &file : nullptr);
    TrainingRun second = train_once(job, problem, stored_first ? nullptr : &file);
    if (stored_first) std::swap(first, second);
    state.SetIterationTime(first.total() + second.total());
    shares.push_back((second.total() - first.total()) / first.total());
    bare.push_back(first.total());
    stored.push_back(second.total());
    before.push_back(second.before - first.before);
    training.push_back(second.training - first.training);
    finishing.push_back(second.finishing);
    closing.push_back(second.closing);
    writer.push_back(second.writer_seconds);
  }
  // Medians: one disturbed run moves them least. The parts are each their
  // own median, so they need not add up to the whole's.
  state.counters["share_pct"] = 100 * median(shares);
  state.counters["bare_ms"] = 1e3 * median(bare);
  state.counters["stored_ms"] = 1e3 * median(stored);
  state.counters["before_ms"] = 1e3 * median(before);
  state.counters["training_ms"] = 1e3 * median(training);
  state.counters["finishing_ms"] = 1e3 * median(finishing);
  state.counters["closing_ms"] = 1e3 * median(closing);
  state.counters["writer_ms"] = 1e3 * median(writer);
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
