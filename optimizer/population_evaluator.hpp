// Population evaluation: a batch of chromosomes in, results by index out.
// The optimizers know only this interface; the thread pool below is one
// backend, and a distributed one can stand beside it.
#pragma once

#include <array>
#include <atomic>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/burr_case.hpp"
#include "core/enum_names.hpp"
#include "core/evaluation_result.hpp"
#include "core/model.hpp"
#include "core/simulator.hpp"
#include "optimizer/constraints.hpp"

namespace deburr {

// How a job with several cases turns their scores into one fitness (SPEC 6).
enum class Aggregation {
  mean,  // of every case score
  min,   // the worst case score
  cvar,  // the mean of the worst share cvar_alpha of the case scores
};

constexpr std::array<EnumName<Aggregation>, 3> enum_names(Aggregation) {
  return {{{Aggregation::mean, "mean"}, {Aggregation::min, "min"}, {Aggregation::cvar, "cvar"}}};
}

// The share of worst cases Aggregation::cvar averages unless a job says
// otherwise (the job key cvar_alpha).
inline constexpr double kDefaultCvarAlpha = 0.2;

// The mean of the case scores, Σ (score / n) in case order.
double mean_score(std::span<const EvaluationResult> per_case);

// The least case score; of equal ones, the first in case order.
double min_score(std::span<const EvaluationResult> per_case);

// The conditional value at risk of the case scores at `alpha` in (0, 1]: the
// mean of the worst k = min(n, max(1, ceil(alpha * n))) of them, with alpha * n
// the double product. The scores are sorted ascending, equal ones in case
// order, and the first k summed as Σ (score / k) in that order. alpha = 1
// gives the mean up to the order of the sum; alpha <= 1 / n the min, exactly.
double cvar_score(std::span<const EvaluationResult> per_case, double alpha);

// One chromosome's fitness from its results on every case: `aggregation` of
// their scores, cvar at `cvar_alpha` (which the other two ignore).
double aggregate_fitness(std::span<const EvaluationResult> per_case, Aggregation aggregation,
                         double cvar_alpha);

// The mean, the min and the CVaR at `cvar_alpha` of one chromosome's case
// scores, as each generation stores them for its best individual.
CaseScoreSummary case_score_summary(std::span<const EvaluationResult> per_case, double cvar_alpha);

// What is being optimised: a model, the cases a chromosome is scored on, and
// how their scores combine, and the bounds every case must meet. A case is a workpiece: its surface
// and, when it has settings of its own (process spread, registration), its own model.
struct Problem {
  Model model;
  std::vector<Case> cases;
  Aggregation aggregation = Aggregation::mean;
  double cvar_alpha = kDefaultCvarAlpha;  // of Aggregation::cvar
  // Case c's own model, when it has one (make_problem() gives every case an
  // entry; a Problem made by hand may leave it empty).
  std::vector<std::optional<Model>> case_models = {};
  Constraints constraints = {};  // none: every chromosome is feasible

  int case_count() const { return static_cast<int>(cases.size()); }

  // The fitness of a chromosome whose results on the cases are `per_case`.
  double fitness(std::span<const EvaluationResult> per_case) const {
    return aggregate_fitness(per_case, aggregation, cvar_alpha);
  }

  // How far a chromosome whose results are `per_case` misses the constraints.
  Violation violation(std::span<const EvaluationResult> per_case) const {
    return constraint_violation(constraints, per_case);
  }

  // What the optimizers rank that chromosome by: its fitness if feasible,
  // else below every feasible one (ranked_fitness()).
  double ranked_fitness(std::span<const EvaluationResult> per_case) const {
    return deburr::ranked_fitness(fitness(per_case), violation(per_case));
  }

  // The model case `c` is scored under: its own, else the job's.
  const Model& model_of(int c) const {
    return c < static_cast<int>(case_models.size()) && case_models[c] ? *case_models[c] : model;
  }

  // Task `task` of a batch for evaluate_lanes(): chromosome task / case_count
  // on case task % case_count, where chromosomes[0] is chromosome
  // `first_individual` of the batch, its result written to `result`.
  PassTask pass_task(std::span<const Genes> chromosomes, long first_individual, long task,
                     EvaluationResult* result) const {
    const int n = case_count();
    const int c = static_cast<int>(task % n);
    return {&chromosomes[task / n - first_individual], &cases[c], result, 0, &model_of(c)};
  }
};

class PopulationEvaluator {
 public:
  virtual ~PopulationEvaluator() = default;

  // Evaluates every chromosome of `batch` on every case of the problem:
  // results[i * case_count + c] is chromosome i on case c. The results do not
  // depend on the backend or its parallelism.
  virtual void evaluate(std::span<const Genes> batch, std::span<EvaluationResult> results) = 0;
};

// A thread count as given, with 0 meaning OpenMP's default: OMP_NUM_THREADS
// if set, else one per processor this process may run on (its affinity).
int resolved_threads(int threads);

// The passes each thread steps at once (evaluate_lanes()) unless told
// otherwise: enough for the processor to overlap their dependency chains
// (docs/BENCHMARKS.md measures 1 to 8).
inline constexpr int kLanes = 4;

// Evaluates on this machine's cores with OpenMP: each thread steps `lanes`
// passes at once (evaluate_lanes()), taking them from a TaskQueue
// (optimizer/task_queue.hpp) that holds the batch, in workspaces of its own
// kept from batch to batch: one batch at a time. The results do not depend
// on threads or lanes.
class ThreadPoolEvaluator : public PopulationEvaluator {
 public:
  // threads = 0: resolved_threads(0). Once `cancel` (if given) is set, no further
  // evaluation starts, so a batch ends within `lanes` evaluations per thread
  // and its results are incomplete: the caller, who set it, discards them.
  ThreadPoolEvaluator(const Problem& problem, int threads,
                      const std::atomic<bool>* cancel = nullptr, int lanes = kLanes);

  void evaluate(std::span<const Genes> batch, std::span<EvaluationResult> results) override;
  int threads() const { return static_cast<int>(workspaces_.size()); }

 private:
  const Problem& problem_;
  std::vector<Workspace> workspaces_;  // one per thread, for every batch
  const std::atomic<bool>* cancel_;
  int lanes_;
};

}  // namespace deburr
