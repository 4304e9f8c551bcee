#include "simulator.hpp"

#include <stdexcept>
#include <string>

#include "pass.hpp"

namespace deburr {

EvaluationResult evaluate(const Model& model, const Genes& genes, const Case& c, Workspace& ws,
                          Trace* trace) {
  if (!trace) {
    // The lanes' loop with one lane: the same code, which the compiler lays
    // out better than a loop of its own (1.68 against 2.05 ms on case1).
    EvaluationResult result;
    bool handed = false;
    evaluate_lanes(model, 1, ws, [&](PassTask& task) {
      if (handed) return false;
      task = {&genes, &c, &result};
      return handed = true;
    });
    return result;
  }
  trace->clear();
  Pass pass;
  pass.start(model, genes, c, ws.lane(0));
  const int steps = model.steps_per_control();
  while (pass.begin_period(trace)) {
    for (int step = 0; step < steps && pass.physics_step(); ++step) {
    }
  }
  return pass.finish();
}

void check_lanes(int lanes) {
  if (lanes < 1 || lanes > kMaxLanes) {
    throw std::invalid_argument("lanes must be 1 to " + std::to_string(kMaxLanes));
  }
}

void evaluate_lanes(const Model& model, int lanes, Workspace& ws, const NextPass& next) {
  check_lanes(lanes);
  std::array<Pass, kMaxLanes> pass;
  std::array<PassTask, kMaxLanes> task;
  std::array<int, kMaxLanes> active;      // the lanes with a pass in flight: active[0 .. in_flight)
  std::array<Pass*, kMaxLanes> stepping;  // the passes still stepping in this period
  int in_flight = 0;
  auto refill = [&](int l) {
    if (!next(task[l])) return false;
    pass[l].start(task[l].model ? *task[l].model : model, *task[l].genes, *task[l].c, ws.lane(l));
    return true;
  };
  for (int l = 0; l < lanes && refill(l); ++l) active[in_flight++] = l;
  const int steps = model.steps_per_control();
  while (in_flight > 0) {
    // The lanes step whole control periods together; a lane whose pass ended
    // (in the last period or at this control instant) takes the next task
    // here, so it idles at most until the period's end.
    int count = 0;
    for (int i = 0; i < in_flight; ++i) {
      const int l = active[i];
      bool begun;
      while (!(begun = pass[l].begin_period(nullptr))) {
        *task[l].result = pass[l].finish();
        if (!refill(l)) break;
      }
      if (begun) {
        stepping[count++] = &pass[l];
      } else {
        active[i--] = active[--in_flight];  // the lanes' order does not matter
      }
    }
    for (int step = 0; step < steps && count > 0; ++step) {
      for (int i = 0; i < count; ++i) {
        if (!stepping[i]->physics_step()) stepping[i--] = stepping[--count];  // failed
      }
    }
  }
}

}  // namespace deburr
