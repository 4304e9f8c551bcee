#include "batch_scoring.hpp"

namespace deburr {

BatchScores score_batch(std::span<const Genes> batch, const std::vector<CaseSpec>& cases,
                        const Settings& settings, Aggregation aggregation, double cvar_alpha,
                        const EvaluatorFactory& factory, Backend backend, int threads) {
  Job job;
  job.settings = settings;
  job.cases = cases;
  job.fitness = aggregation;
  job.cvar_alpha = cvar_alpha;
  const Problem problem = make_problem(job);
  Evaluator evaluator = factory.make(job, problem, backend, threads);
  BatchScores scores;
  scores.results.resize(batch.size() * cases.size());
  evaluator.evaluator->evaluate(batch, scores.results);
  const std::span<const EvaluationResult> results(scores.results);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    scores.fitness.push_back(problem.fitness(results.subspan(i * cases.size(), cases.size())));
  }
  return scores;
}

}  // namespace deburr
