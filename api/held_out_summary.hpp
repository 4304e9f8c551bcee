// A run's selected rules on training, validation and test side by side: the
// figures every front end shows of a run with held-out sets (`deburr best`,
// `show`, train's summary, the HTTP API, the Python module and the
// dashboard), computed here once from the stored rows, and each validation
// and test workpiece against the job's [constraints].
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/evaluation_result.hpp"
#include "optimizer/job.hpp"
#include "storage/run_store.hpp"

namespace deburr {

// The passes of one rule base on the workpieces of one set.
struct SetFigures {
  double fitness = 0;             // the job's fitness over the set (never the ranked fitness)
  CaseScoreSummary scores;        // mean, min and CVaR at the job's cvar_alpha
  double worst_removed_frac = 0;  // the lowest share of burr removed on any workpiece
  double max_burr_left = 0;       // the highest on any [m]
  double max_gouge = 0;           // the deepest on any [m]
  double max_force = 0;           // the largest |F1| or |F2| of any pass [N]
  int workpieces = 0;
  // Of a job with [constraints]: the workpieces meeting every bound whose
  // pass did not fail (a violation of 0 on their own).
  std::optional<int> feasible;
};

// training − test of two figures, how much the rules lose on unseen workpieces.
struct GeneralisationGap {
  double fitness = 0;
  double cvar = 0;
};

// One validation or test workpiece's pass with the selected rules.
struct HeldOutWorkpiece {
  HeldOutSet set = HeldOutSet::validation;
  std::string name;  // its label, as runs list cases
  EvaluationResult result;
  // Against the job's [constraints] (constraint_violation() of this pass
  // alone); none for a job without them.
  std::optional<Violation> violation;
};

struct HeldOutSummary {
  int gen = 0, idx = 0;  // the selected rules
  SetFigures training;
  std::optional<SetFigures> validation;      // none: not scored on a validation set
  std::optional<SetFigures> test;            // none: not (yet) scored on a test set
  std::optional<GeneralisationGap> gap;      // with a test set
  std::vector<HeldOutWorkpiece> workpieces;  // the validation set's, then the test set's, in order
};

// The summary of `selected` (one individual of a run of `job`), scored on the
// job's validation set as `validation` and on its test set as `test`.
HeldOutSummary summarise_held_out(const Job& job, const StoredIndividual& selected,
                                  const std::optional<HeldOutScore>& validation,
                                  const std::optional<HeldOutScore>& test);

// The summary of `run`'s selected rules `selected` from the stored rows:
// none when neither their validation results nor the run's test results are
// stored (a run without held-out sets, or not scored on them yet). InputError
// when the stored job is not valid or its held-out sets do not match the
// stored results.
std::optional<HeldOutSummary> held_out_summary(RunStore& store, const RunInfo& run,
                                               const StoredIndividual& selected);

// {"gen", "idx", "training", "validation", "test" (each: fitness, mean, min,
// cvar, worst_removed_frac, max_burr_left, max_gouge, max_force, workpieces,
// feasible; null for a set not scored), "gap" ({fitness, cvar} or null) and
// "workpieces" (each: set, case, the result's fields and "constraints", as
// an individual's)}.
nlohmann::json held_out_summary_json(const HeldOutSummary& summary);

}  // namespace deburr
