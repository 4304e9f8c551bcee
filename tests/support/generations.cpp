#include "support/generations.hpp"

namespace deburr::test {

GenerationRecord synthetic_generation(int gen, int population, int cases) {
  GenerationRecord record;
  record.generation = gen;
  for (int i = 0; i < population; ++i) {
    Genes genes{};
    genes[0] = gen + 1e-3 * i;
    record.population.push_back(genes);
    record.carried_from.push_back(i == 0 && gen > 0 ? 0 : -1);
    for (int c = 0; c < cases; ++c) {
      EvaluationResult r;
      r.score = i + 0.5 * c;
      r.fail_reason = c == 1 ? FailReason::too_slow : FailReason::none;
      record.results.push_back(r);
    }
    record.fitness.push_back(i);
  }
  record.evaluated = population;
  record.evaluations = static_cast<long>(gen + 1) * population;
  summarise_fitness(record);
  record.optimizer_state = nlohmann::json::object();
  return record;
}

}  // namespace deburr::test
