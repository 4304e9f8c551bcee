#include "generation_one.hpp"

#include <memory>

#include "optimizer/job.hpp"

namespace deburr {

std::vector<Genes> generation_one(const Problem& problem, int population) {
  Job job;
  job.es.population = population;
  std::unique_ptr<Optimizer> es = make_optimizer(job);
  const Proposal initial = es->ask();
  ThreadPoolEvaluator evaluator(problem, 2);
  std::vector<EvaluationResult> results(initial.population.size());
  evaluator.evaluate(initial.population, results);
  std::vector<double> fitness;
  for (const EvaluationResult& r : results) fitness.push_back(r.score);
  es->tell(fitness);
  const Proposal next = es->ask();
  std::vector<Genes> children;
  for (std::size_t i = 0; i < next.population.size(); ++i) {
    if (next.carried_from[i] < 0) children.push_back(next.population[i]);
  }
  return children;
}

}  // namespace deburr
