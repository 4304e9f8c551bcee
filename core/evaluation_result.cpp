#include "evaluation_result.hpp"

#include <algorithm>

namespace deburr {

BurrRemoval burr_removal(std::span<const EvaluationResult> results) {
  BurrRemoval removal;
  const double n = static_cast<double>(results.size());
  for (const EvaluationResult& r : results) {
    removal.removed_frac += r.removed_frac / n;
    removal.max_burr_left = std::max(removal.max_burr_left, r.max_burr_left);
  }
  return removal;
}

const HeldOutScore* validation_best(std::span<const HeldOutScore> scores) {
  const HeldOutScore* best = nullptr;
  for (const HeldOutScore& s : scores) {
    if (!best || s.fitness > best->fitness || (s.fitness == best->fitness && s.index < best->index))
      best = &s;
  }
  return best;
}

}  // namespace deburr
