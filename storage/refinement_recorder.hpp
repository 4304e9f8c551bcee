// RefinementRecorder: stores a refinement's best-so-far after every
// evaluation, committing in batches so that storing stays small beside the
// simulations.
#pragma once

#include <cstdint>
#include <vector>

#include "storage/run_store.hpp"

namespace deburr {

class RefinementRecorder {
 public:
  static constexpr int kBatch = 20;

  RefinementRecorder(RunStore& store, std::int64_t refinement)
      : store_(store), refinement_(refinement) {}

  // Buffers one evaluation, in order, storing the buffer once it holds kBatch.
  void add(const RefinementPoint& point);

  // Stores what is still buffered.
  void flush();

 private:
  RunStore& store_;
  std::int64_t refinement_;
  std::vector<RefinementPoint> pending_;
};

}  // namespace deburr
