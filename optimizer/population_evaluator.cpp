#include "population_evaluator.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>

#include "core/simulator.hpp"

namespace deburr {

std::string_view aggregation_name(Aggregation aggregation) {
  return aggregation == Aggregation::mean ? "mean" : "min";
}

double aggregate_fitness(std::span<const EvaluationResult> per_case, Aggregation aggregation) {
  const double n = static_cast<double>(per_case.size());
  double fitness = aggregation == Aggregation::mean ? 0 : per_case.front().score;
  for (const EvaluationResult& r : per_case) {
    fitness = aggregation == Aggregation::mean ? fitness + r.score / n : std::min(fitness, r.score);
  }
  return fitness;
}

ThreadPoolEvaluator::ThreadPoolEvaluator(const Problem& problem, int threads,
                                         const std::atomic<bool>* cancel, int lanes)
    : problem_(problem), threads_(resolved_threads(threads)), cancel_(cancel), lanes_(lanes) {}

int resolved_threads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

void evaluate_tasks(const Problem& problem, std::span<const Genes> chromosomes,
                    long first_individual, long first_task, std::span<EvaluationResult> results,
                    int threads, const std::atomic<bool>* cancel, int lanes) {
  check_lanes(lanes);  // before the threads: an exception cannot leave them
  const int cases = problem.case_count();
  const long tasks = static_cast<long>(results.size());
  // Handed out one at a time to whichever thread has a lane free: passes
  // differ in length, so a static split would leave a thread idle.
  std::atomic<long> next_task{0};
  auto next = [&](PassTask& pass) {
    if (cancel && cancel->load(std::memory_order_relaxed)) return false;
    const long i = next_task.fetch_add(1, std::memory_order_relaxed);
    if (i >= tasks) return false;
    const long task = first_task + i;
    pass = {&chromosomes[task / cases - first_individual], &problem.cases[task % cases],
            &results[i]};
    return true;
  };
#pragma omp parallel num_threads(threads)
  {
    Workspace workspace;
    evaluate_lanes(problem.model, lanes, workspace, next);
  }
}

void ThreadPoolEvaluator::evaluate(std::span<const Genes> batch,
                                   std::span<EvaluationResult> results) {
  if (results.size() != batch.size() * problem_.cases.size()) {
    throw std::invalid_argument("results must hold one entry per chromosome and case");
  }
  evaluate_tasks(problem_, batch, 0, 0, results, threads_, cancel_, lanes_);
}

}  // namespace deburr
