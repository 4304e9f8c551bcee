#include "support/generations.hpp"

#include <cmath>

namespace deburr::test {

StoredGeneration synthetic_generation(int gen, int population, int cases) {
  StoredGeneration generation;
  generation.gen = gen;
  for (int i = 0; i < population; ++i) {
    StoredIndividual& individual = generation.individuals.emplace_back();
    individual.gen = gen;
    individual.idx = i;
    individual.genes[0] = gen + 1e-3 * i;
    if (i == 0 && gen > 0) individual.carried_from = 0;
    for (int c = 0; c < cases; ++c) {
      EvaluationResult r;
      r.score = i + 0.5 * c;
      r.fail_reason = c == 1 ? FailReason::too_slow : FailReason::none;
      individual.results.push_back(r);
    }
    individual.fitness = i;
  }
  // The fitness 0, 1, .., population - 1 summarised.
  generation.best = population - 1;
  generation.best_index = population - 1;
  generation.mean = (population - 1) / 2.0;
  generation.stddev = std::sqrt((1.0 * population * population - 1) / 12);
  generation.evaluated = population;
  generation.evaluations = static_cast<long>(gen + 1) * population;
  generation.optimizer_state = nlohmann::json::object();
  return generation;
}

}  // namespace deburr::test
