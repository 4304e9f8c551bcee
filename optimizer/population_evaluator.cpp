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

void ThreadPoolEvaluator::evaluate(std::span<const Genes> batch,
                                   std::span<EvaluationResult> results) {
  if (results.size() != batch.size() * problem_.cases.size()) {
    throw std::invalid_argument("results must hold one entry per chromosome and case");
  }
  check_lanes(lanes_);  // before the threads: an exception cannot leave them
  const long tasks = static_cast<long>(results.size());
  // Handed out one at a time to whichever thread has a lane free.
  std::atomic<long> next_task{0};
  auto next = [&](PassTask& pass) {
    if (cancel_ && cancel_->load(std::memory_order_relaxed)) return false;
    const long task = next_task.fetch_add(1, std::memory_order_relaxed);
    if (task >= tasks) return false;
    pass = problem_.pass_task(batch, 0, task, &results[task]);
    return true;
  };
#pragma omp parallel num_threads(threads_)
  {
    Workspace workspace;
    evaluate_lanes(problem_.model, lanes_, workspace, next);
  }
}

}  // namespace deburr
