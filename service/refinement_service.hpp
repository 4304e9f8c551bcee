// Refinement of a stored run's chromosome with NLopt, stored with the run as
// a comparison baseline: the entry point `deburr refine` and any other front
// end use.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "optimizer/nlopt_refiner.hpp"
#include "service/evaluator_factory.hpp"
#include "storage/run_store.hpp"

namespace deburr {

struct RefineRequest {
  std::string run;            // id or name
  std::string from = "best";  // best (of the run), initial (best of generation 0) or a genes file
  RefineConfig config;        // its gene bounds are the run's
  int threads = 0;
  Backend backend = Backend::automatic;
};

struct RefinementSummary {
  std::int64_t id = 0;  // the stored refinement
  RunInfo run;
  RefineConfig config;
  RefineResult result;
  Genes best{};                                // the start, if nothing was evaluated
  std::vector<EvaluationResult> best_results;  // the best's passes, one per case
};

// Refines the chromosome `request` names, storing every evaluation's best so
// far in the results database at `db_path`. `on_start` is called once the refinement is stored,
// before its first evaluation; `progress`, if given, is told of every evaluation. Stops early
// (return code FORCED_STOP) once `interrupt` is set.
RefinementSummary refine_run(const std::string& db_path, const RefineRequest& request,
                             const EvaluatorFactory& factory, const std::atomic<bool>& interrupt,
                             const std::function<void(const RefinementSummary&)>& on_start = {},
                             RefinementObserver* progress = nullptr);

}  // namespace deburr
