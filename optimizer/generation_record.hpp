// GenerationRecord: one finished generation of a run, as the training loop
// reports it to its observers and storage keeps it. Plain data.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <vector>

#include "core/evaluation_result.hpp"
#include "core/rule_layout.hpp"
#include "optimizer/constraints.hpp"

namespace deburr {

// One finished generation, as observers see it and storage keeps it.
struct GenerationRecord {
  int generation = 0;
  std::vector<Genes> population;
  std::vector<int> carried_from;          // see Proposal
  std::vector<EvaluationResult> results;  // population × cases, see PopulationEvaluator
  std::vector<double> fitness;            // ranked_fitness(): the fitness if feasible
  // Each individual's violation of the job's constraints; empty when the
  // job sets none.
  std::vector<Violation> violations;
  int evaluated = 0;                      // chromosomes evaluated in this generation
  long evaluations = 0;                   // chromosomes evaluated so far in the run
  double best = 0, mean = 0, stddev = 0;  // of fitness over the population
  int best_index = 0;                     // first individual with the best fitness
  // The best individual's case scores: mean, min and CVaR at the job's
  // cvar_alpha. None for a generation stored before they were kept.
  std::optional<CaseScoreSummary> best_scores;
  double seconds = 0;  // wall time to produce and evaluate it
  nlohmann::json optimizer_state;
  // With a validation set: the job's validation_top_k best individuals by
  // training fitness (ties: the lower index), best first, scored there.
  std::vector<HeldOutScore> validation;

  // The results of individual i, one per case.
  std::span<const EvaluationResult> results_of(int i) const {
    const std::size_t cases = population.empty() ? 0 : results.size() / population.size();
    return std::span(results).subspan(static_cast<std::size_t>(i) * cases, cases);
  }
};

// Fills best, mean, stddev (population) and best_index from fitness.
void summarise_fitness(GenerationRecord& record);

class GenerationObserver {
 public:
  virtual ~GenerationObserver() = default;
  // Called once per generation, in order; storage commits here.
  virtual void on_generation(const GenerationRecord& record) = 0;
};

}  // namespace deburr
