#include "comparison.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace deburr {

std::vector<ComparedSeries> compared_series(RunStore& store, const RunInfo& run) {
  std::vector<ComparedSeries> all;
  ComparedSeries optimizer{run.optimizer, {}};
  double best = 0;
  for (const GenerationSummary& g : store.generations(run.id)) {
    best = optimizer.points.empty() ? g.best : std::max(best, g.best);
    optimizer.points.emplace_back(g.evaluations, best);
  }
  all.push_back(optimizer);
  for (const RefinementInfo& r : store.refinements(run.id)) {
    ComparedSeries refinement{fmt::format("refinement {} {} from {}", r.id, r.algorithm, r.start),
                              {}};
    for (const RefinementPoint& p : store.refinement_points(r.id)) {
      refinement.points.emplace_back(p.evaluation, p.best_so_far);
    }
    all.push_back(refinement);
  }
  return all;
}

std::optional<double> best_at(const ComparedSeries& series, long evaluations) {
  std::optional<double> best;
  for (const auto& [spent, value] : series.points) {
    if (spent > evaluations) break;
    best = value;
  }
  return best;
}

nlohmann::json comparison_json(const RunInfo& run, const std::vector<ComparedSeries>& series) {
  nlohmann::json out = {
      {"run", run.id}, {"objective", run.objective}, {"series", nlohmann::json::array()}};
  for (const ComparedSeries& s : series) {
    out["series"].push_back({{"name", s.name}, {"points", s.points}});
  }
  return out;
}

}  // namespace deburr
