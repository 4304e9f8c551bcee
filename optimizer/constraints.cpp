#include "constraints.hpp"

#include <algorithm>
#include <cmath>

#include "core/burr_case.hpp"

namespace deburr {

namespace {

constexpr double kMillimetresPerMetre = 1000;

// One bound's share of the violation of one pass whose measure is `m`.
double normalised_excess(double m, double bound) {
  const double excess = std::max(0.0, m - bound);
  return bound > 0 ? excess / bound : excess;
}

// Adds one pass's measure `m` against `bound` (if set) to `violation`: its
// normalised excess to the total, and m - bound to the bound's worst miss.
void add_measure(const std::optional<double>& bound, double m, std::optional<double>& worst_miss,
                 double& total) {
  if (!bound) return;
  total += normalised_excess(m, *bound);
  worst_miss = worst_miss ? std::max(*worst_miss, m - *bound) : m - *bound;
}

}  // namespace

Violation constraint_violation(const Constraints& constraints,
                               std::span<const EvaluationResult> per_case) {
  Violation v;
  if (!constraints.any()) return v;
  for (const EvaluationResult& r : per_case) {
    add_measure(constraints.burr_left, r.max_burr_left * kMillimetresPerMetre, v.burr_left,
                v.total);
    add_measure(constraints.gouge, r.max_gouge * kMillimetresPerMetre, v.gouge, v.total);
    add_measure(constraints.max_force, std::max(r.max_abs_f1, r.max_abs_f2), v.max_force, v.total);
    // As an upper bound on the share left, 1 - removed_frac, normalised by
    // the share the bound leaves; its miss is then the bound less the share removed.
    if (constraints.removed) {
      add_measure(1 - *constraints.removed, 1 - r.removed_frac, v.removed, v.total);
    }
    if (r.failed()) v.total += kFailedPassViolation;
  }
  return v;
}

double ranked_fitness(double fitness, const Violation& violation) {
  return violation.feasible() ? fitness : kInfeasibleFitness - violation.total;
}

bool is_feasible_rank(double ranked) { return ranked >= kInfeasibleFitness; }

double violation_of_rank(double ranked) {
  return is_feasible_rank(ranked) ? 0 : kInfeasibleFitness - ranked;
}

double lowest_score(const Settings& settings) {
  return -(settings.W1 / 2) * std::exp(settings.p3_gouge * kInstabilityWindow);
}

}  // namespace deburr
