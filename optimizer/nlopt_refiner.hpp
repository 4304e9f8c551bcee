// NLopt refinement (SPEC 8): a comparison baseline that maximises the same
// ranked fitness as training (the fitness, below which every infeasible
// chromosome ranks when the job has constraints), from one chromosome, within the gene bounds, with
// an evaluation budget. Every evaluation is reported, so best-so-far against evaluations can be
// stored and compared with the ES.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "optimizer/population_evaluator.hpp"

namespace deburr {

// The algorithms a refinement may use: derivative-free local ones, and
// NLopt's global ones for reference.
std::span<const std::string_view> refine_algorithms();

struct RefineConfig {
  std::string algorithm = "LN_BOBYQA";
  int max_evals = 500;
  double step = 3;         // initial step of the local algorithms [table units]
  std::uint64_t seed = 1;  // for the stochastic global algorithms
  double gene_min = -100;
  double gene_max = 100;

  // Throws InputError for an unknown algorithm or a bad budget or step.
  void validate() const;
};

struct RefineResult {
  Genes best{};
  double best_fitness = 0;
  double start_fitness = 0;
  int evaluations = 0;
  std::string return_code;  // NLopt's result, e.g. "MAXEVAL_REACHED"
};

class RefinementObserver {
 public:
  virtual ~RefinementObserver() = default;
  // Called after evaluation `n` (1-based) with its fitness and the best so far.
  virtual void on_evaluation(int n, const Genes& genes, double fitness, double best_so_far) = 0;
};

// Refines `start` (clamped into the gene bounds). Stops early, with return
// code "FORCED_STOP", when `interrupt` is set.
RefineResult refine(const Problem& problem, PopulationEvaluator& evaluator, const Genes& start,
                    const RefineConfig& config, RefinementObserver& observer,
                    const std::atomic<bool>& interrupt);

}  // namespace deburr
