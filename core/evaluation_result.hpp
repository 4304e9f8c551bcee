// EvaluationResult: everything one simulated deburring pass reports (SPEC 6).
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "core/enum_names.hpp"

namespace deburr {

// The reasons SPEC 4 names, and non_finite: a pass whose score is not a
// finite number. The settings' ranges keep every score finite, so it marks a
// defect, or settings that bypassed validation, rather than a way to fail.
enum class FailReason { none, too_slow, force_limit, unstable, non_finite };

constexpr std::array<EnumName<FailReason>, 5> enum_names(FailReason) {
  return {{{FailReason::none, "none"},
           {FailReason::too_slow, "too_slow"},
           {FailReason::force_limit, "force_limit"},
           {FailReason::unstable, "unstable"},
           {FailReason::non_finite, "non_finite"}}};
}

// One pass's result. A failed pass scores 0 (score, its parts and q) but
// keeps its diagnostics: count, forces and the surface measures.
struct EvaluationResult {
  double score = 0;          // total: position_part + force_part + time_term
  double score1 = 0;         // raw position sum: over the samples (paper), the line cells (line)
  double score2 = 0;         // raw force sum over the samples
  double position_part = 0;  // paper: W1 score1 / (2 count); line: W1 score1 / (2 n)
  double force_part = 0;     // W2 score2 / (2 count), times q
  double time_term = 0;      // (100 - W1 - W2) exp(-p2 count), times q
  double q = 0;              // share of the possible improvement achieved (1 for paper)
  int count = 0;             // control instants used (see SPEC 4 for failures)
  FailReason fail_reason = FailReason::none;
  double max_abs_f1 = 0;     // over all physics steps [N]
  double max_abs_f2 = 0;     // over all physics steps [N]
  double max_gouge = 0;      // deepest cut below the line, cells in [0, L] [m]
  double max_burr_left = 0;  // highest material left above the line [m]
  double removed_frac = 0;   // share of the initial burr removed from the line (1: none was there)

  bool failed() const { return fail_reason != FailReason::none; }
};

// What the passes of one rule base (one per case) did to the burr: the mean
// share removed, Σ (removed_frac_c / n) in case order, and the highest burr
// left on any case [m].
struct BurrRemoval {
  double removed_frac = 0;
  double max_burr_left = 0;
};

BurrRemoval burr_removal(std::span<const EvaluationResult> results);

// The scores of the passes of one rule base (one per case) in three figures:
// their mean, their min and their CVaR at a job's cvar_alpha (the mean of the
// worst share of them; docs/MODEL.md). A generation stores them for its best
// individual, whatever the job's fitness.
struct CaseScoreSummary {
  double mean = 0;
  double min = 0;
  double cvar = 0;
};

// One individual scored on a held-out set (validation or test): its index in
// its generation, its fitness there and its results, one per case of the set.
struct HeldOutScore {
  int index = 0;
  double fitness = 0;
  std::vector<EvaluationResult> results;
};

// The validation best of `scores`: the highest fitness, of equal ones the
// lowest index; null when there are none.
const HeldOutScore* validation_best(std::span<const HeldOutScore> scores);

// How far the passes of one rule base (one per training workpiece) miss a
// job's [constraints] (optimizer/constraints.hpp computes it); a generation
// stores it for every individual.
struct Violation {
  // Σ over workpieces and bounds of max(0, m - b) / b (max(0, m) in mm for a
  // gouge bound of 0), plus kFailedPassViolation per failed pass.
  double total = 0;
  // Per bound: the most any workpiece's measure m exceeds it, max of m - b
  // in the bound's unit (negative: every workpiece meets it with that
  // margin); none for a bound the job does not set. For the share of burr
  // removed, a lower bound, the miss is the bound less the least share any
  // workpiece had removed.
  std::optional<double> burr_left, gouge, max_force, removed;

  bool feasible() const { return total == 0; }
};

}  // namespace deburr
