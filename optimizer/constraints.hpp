// Tolerance constraints: upper bounds that every training workpiece of a job
// must meet (its [constraints] table), how far one individual's results miss
// them, and the ranked fitness that puts every feasible individual above
// every infeasible one (docs/MODEL.md, "Constraints"). Every optimizer ranks
// by it; the violation is the one measure any later ranking reuses.
#pragma once

#include <optional>
#include <span>

#include "core/evaluation_result.hpp"
#include "core/settings.hpp"

namespace deburr {

// Bounds on what a pass leaves and the forces it uses; a bound left out is
// none.
struct Constraints {
  std::optional<double> burr_left;  // highest burr left on the line [mm], > 0
  std::optional<double> gouge;      // deepest gouge [mm], >= 0
  std::optional<double> max_force;  // largest |F1| and |F2| of the pass [N], > 0
  // The least share of a workpiece's burr a pass removes (removed_frac), in
  // [0, 1]: the one lower bound. A burr left bound weighs a 0.05 mm remnant
  // alike on a 0.1 mm burr and on a 3 mm one; this one weighs it by the burr.
  std::optional<double> removed;

  bool any() const { return burr_left || gouge || max_force || removed; }
};

// What a failed pass adds to a Violation's total (core/evaluation_result.hpp),
// on top of its measures: as much as missing one bound by its own size.
inline constexpr double kFailedPassViolation = 1;

// The ranked fitness of a violation v > 0 is kInfeasibleFitness - v: below
// the lowest score a job with constraints may have (lowest_score()).
inline constexpr double kInfeasibleFitness = -1e6;

// The violation of the passes `per_case` (one per workpiece); zero, however
// they went, when `constraints` sets no bound.
Violation constraint_violation(const Constraints& constraints,
                               std::span<const EvaluationResult> per_case);

// The scalar every optimizer ranks by: `fitness` for a feasible individual,
// else kInfeasibleFitness - the violation.
double ranked_fitness(double fitness, const Violation& violation);

// Whether a ranked fitness is a feasible individual's, and the violation an
// infeasible one's holds (0 for a feasible one).
bool is_feasible_rank(double ranked);
double violation_of_rank(double ranked);

// The lowest score a pass can have under `settings`: every cell or sample of
// the position term gouged as deep as a pass may go without failing,
// -(W1 / 2) exp(p3_gouge kInstabilityWindow); the other parts are >= 0.
double lowest_score(const Settings& settings);

}  // namespace deburr
