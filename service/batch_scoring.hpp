// Scoring a batch of chromosomes: each one on every case of a list, under
// given settings, with its case scores combined into one fitness as a
// training job combines them. The Python module's evaluate_batch.
#pragma once

#include <span>
#include <vector>

#include "core/evaluation_result.hpp"
#include "core/rule_layout.hpp"
#include "core/settings.hpp"
#include "optimizer/job.hpp"
#include "service/evaluator_factory.hpp"

namespace deburr {

struct BatchScores {
  std::vector<EvaluationResult> results;  // results[i * cases + c]: chromosome i on case c
  std::vector<double> fitness;            // per chromosome: its case scores aggregated
};

// Every chromosome of `batch` on every case of `cases` under `settings`
// (validated here: InputError), each one's case scores combined by
// `aggregation` (aggregate_fitness; cvar at `cvar_alpha`). The results do not
// depend on the backend or the threads.
BatchScores score_batch(std::span<const Genes> batch, const std::vector<CaseSpec>& cases,
                        const Settings& settings, Aggregation aggregation, double cvar_alpha,
                        const EvaluatorFactory& factory, Backend backend, int threads);

}  // namespace deburr
