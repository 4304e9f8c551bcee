#include "refinement_recorder.hpp"

namespace deburr {

void RefinementRecorder::on_evaluation(int n, const Genes&, double fitness, double best_so_far) {
  pending_.push_back({n, fitness, best_so_far});
  if (static_cast<int>(pending_.size()) >= kBatch) flush();
}

void RefinementRecorder::flush() {
  if (pending_.empty()) return;
  store_.add_refinement_points(refinement_, pending_);
  pending_.clear();
}

}  // namespace deburr
