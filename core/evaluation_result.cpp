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

}  // namespace deburr
