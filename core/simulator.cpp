#include "simulator.hpp"

#include <stdexcept>
#include <string>

#include "pass.hpp"

namespace deburr {

EvaluationResult evaluate(const Model& model, const Genes& genes, const Case& c, Workspace& ws,
                          Trace* trace) {
  if (trace) trace->clear();
  Pass pass;
  pass.start(model, genes, c, ws.lane(0));
  while (pass.advance(trace)) {
  }
  return pass.finish();
}

void evaluate_lanes(const Model& model, int lanes, Workspace& ws, const NextPass& next) {
  if (lanes < 1 || lanes > kMaxLanes) {
    throw std::invalid_argument("lanes must be 1 to " + std::to_string(kMaxLanes));
  }
  std::array<Pass, kMaxLanes> pass;
  std::array<PassTask, kMaxLanes> task;
  // lane[0 .. active) are the lanes with a pass in flight.
  std::array<int, kMaxLanes> lane;
  int active = 0;
  auto refill = [&](int l) {
    if (!next(task[l])) return false;
    pass[l].start(model, *task[l].genes, *task[l].c, ws.lane(l));
    return true;
  };
  for (int l = 0; l < lanes; ++l) {
    if (!refill(l)) break;
    lane[active++] = l;
  }
  while (active > 0) {
    for (int i = 0; i < active; ++i) {
      const int l = lane[i];
      if (pass[l].advance(nullptr)) continue;
      *task[l].result = pass[l].finish();
      if (!refill(l)) lane[i--] = lane[--active];  // the lanes' order does not matter
    }
  }
}

}  // namespace deburr
