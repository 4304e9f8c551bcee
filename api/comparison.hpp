// `deburr compare`: a run's optimizer and each of its refinements on one
// axis, the best fitness so far against the evaluations spent.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "storage/run_store.hpp"

namespace deburr {

struct ComparedSeries {
  std::string name;  // the run's optimizer, or "refinement 2 LN_SBPLX from best"
  std::vector<std::pair<long, double>> points;  // evaluations spent -> best so far
};

// The run's optimizer first (its generations' best so far), then each of
// its refinements, oldest first.
std::vector<ComparedSeries> compared_series(RunStore& store, const RunInfo& run);

// The best so far of `series` after `evaluations`; none before its first point.
std::optional<double> best_at(const ComparedSeries& series, long evaluations);

// {"run", "objective", "series": [{"name", "points": [[evaluations, best], ...]}]}.
nlohmann::json comparison_json(const RunInfo& run, const std::vector<ComparedSeries>& series);

}  // namespace deburr
