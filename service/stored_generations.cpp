#include "stored_generations.hpp"

#include <utility>

namespace deburr {

namespace {

// Calls visit(a field of GenerationRecord, the same of StoredGeneration) for
// each field of a generation's summary: the one correspondence both
// conversions follow.
template <typename Visit>
void for_each_summary_field(const Visit& visit) {
  visit(&GenerationRecord::generation, &StoredGeneration::gen);
  visit(&GenerationRecord::best, &StoredGeneration::best);
  visit(&GenerationRecord::mean, &StoredGeneration::mean);
  visit(&GenerationRecord::stddev, &StoredGeneration::stddev);
  visit(&GenerationRecord::best_index, &StoredGeneration::best_index);
  visit(&GenerationRecord::best_scores, &StoredGeneration::best_scores);
  visit(&GenerationRecord::evaluated, &StoredGeneration::evaluated);
  visit(&GenerationRecord::evaluations, &StoredGeneration::evaluations);
  visit(&GenerationRecord::seconds, &StoredGeneration::wall_seconds);
}

}  // namespace

StoredGeneration stored_generation(const GenerationRecord& record) {
  StoredGeneration stored;
  for_each_summary_field(
      [&](auto of_record, auto of_stored) { stored.*of_stored = record.*of_record; });
  stored.optimizer_state = record.optimizer_state;
  stored.validation = record.validation;
  stored.individuals.reserve(record.population.size());
  for (std::size_t i = 0; i < record.population.size(); ++i) {
    const int idx = static_cast<int>(i);
    const std::span<const EvaluationResult> results = record.results_of(idx);
    StoredIndividual& individual = stored.individuals.emplace_back();
    individual.gen = record.generation;
    individual.idx = idx;
    individual.fitness = record.fitness[i];
    if (record.carried_from[i] >= 0) individual.carried_from = record.carried_from[i];
    individual.genes = record.population[i];
    individual.results.assign(results.begin(), results.end());
    if (!record.violations.empty()) individual.violation = record.violations[i];
  }
  return stored;
}

GenerationRecord generation_record(StoredGeneration stored) {
  GenerationRecord record;
  for_each_summary_field(
      [&](auto of_record, auto of_stored) { record.*of_record = stored.*of_stored; });
  record.optimizer_state = std::move(stored.optimizer_state);
  record.validation = std::move(stored.validation);
  for (const StoredIndividual& individual : stored.individuals) {
    record.population.push_back(individual.genes);
    record.carried_from.push_back(individual.carried_from.value_or(-1));
    record.fitness.push_back(individual.fitness);
    if (individual.violation) record.violations.push_back(*individual.violation);
    record.results.insert(record.results.end(), individual.results.begin(),
                          individual.results.end());
  }
  return record;
}

}  // namespace deburr
