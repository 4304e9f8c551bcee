#include "refinement_recorder.hpp"

namespace deburr {

void RefinementRecorder::add(const RefinementPoint& point) {
  pending_.push_back(point);
  if (static_cast<int>(pending_.size()) >= kBatch) flush();
}

void RefinementRecorder::flush() {
  if (pending_.empty()) return;
  store_.add_refinement_points(refinement_, pending_);
  pending_.clear();
}

}  // namespace deburr
