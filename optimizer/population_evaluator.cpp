#include "population_evaluator.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "optimizer/task_queue.hpp"

namespace deburr {

double mean_score(std::span<const EvaluationResult> per_case) {
  const double n = static_cast<double>(per_case.size());
  double mean = 0;
  for (const EvaluationResult& r : per_case) mean += r.score / n;
  return mean;
}

double min_score(std::span<const EvaluationResult> per_case) {
  double min = per_case.front().score;
  for (const EvaluationResult& r : per_case) min = std::min(min, r.score);
  return min;
}

double cvar_score(std::span<const EvaluationResult> per_case, double alpha) {
  const std::size_t n = per_case.size();
  const auto worst = static_cast<std::size_t>(std::ceil(alpha * static_cast<double>(n)));
  const std::size_t k = std::min(n, std::max<std::size_t>(1, worst));
  std::vector<double> scores;
  scores.reserve(n);
  for (const EvaluationResult& r : per_case) scores.push_back(r.score);
  std::stable_sort(scores.begin(), scores.end());
  // Summed from the first term rather than from 0, so that k = 1 is the min
  // to the bit (0 + -0.0 would be +0.0).
  const double count = static_cast<double>(k);
  double cvar = scores[0] / count;
  for (std::size_t i = 1; i < k; ++i) cvar += scores[i] / count;
  return cvar;
}

double aggregate_fitness(std::span<const EvaluationResult> per_case, Aggregation aggregation,
                         double cvar_alpha) {
  switch (aggregation) {
    case Aggregation::mean:
      return mean_score(per_case);
    case Aggregation::min:
      return min_score(per_case);
    case Aggregation::cvar:
      return cvar_score(per_case, cvar_alpha);
  }
  throw std::logic_error("unknown aggregation");
}

CaseScoreSummary case_score_summary(std::span<const EvaluationResult> per_case, double cvar_alpha) {
  return {mean_score(per_case), min_score(per_case), cvar_score(per_case, cvar_alpha)};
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
