#include "population_evaluator.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>

#include "optimizer/task_queue.hpp"

namespace deburr {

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
    : problem_(problem),
      workspaces_(static_cast<std::size_t>(resolved_threads(threads))),
      cancel_(cancel),
      lanes_(lanes) {}

int resolved_threads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

void ThreadPoolEvaluator::evaluate(std::span<const Genes> batch,
                                   std::span<EvaluationResult> results) {
  if (results.size() != batch.size() * problem_.cases.size()) {
    throw std::invalid_argument("results must hold one entry per chromosome and case");
  }
  TaskQueue queue(problem_, cancel_);
  queue.add(batch, 0, 0, results);
  queue.run(lanes_, workspaces_);
}

}  // namespace deburr
