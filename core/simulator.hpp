// The deterministic deburring simulator (SPEC 2-4): one pass of the tool along
// the line under a rule base, scored (SPEC 6).
//
//   Model model(settings);            // validated once, shared read-only
//   Case c = make_builtin_case("case1", settings);
//   Workspace ws;                      // one per thread, reused
//   EvaluationResult r = evaluate(model, genes, c, ws);
//
// evaluate() reads the model and the case and writes only the workspace (and
// the optional trace), so any number of evaluations can run at once, each
// with its own workspace. The physics loop allocates nothing.
#pragma once

#include <array>
#include <functional>
#include <span>
#include <vector>

#include "burr_case.hpp"
#include "evaluation_result.hpp"
#include "model.hpp"
#include "rule_layout.hpp"

namespace deburr {

// One control instant of a pass, for plots. The impedance and the commanded
// point are those in force for the period that starts here (after the rule
// update); the forces are the sample forces of the instant.
struct TraceRow {
  double t;         // [s]
  double x1, x2;    // tool position [m]
  double v1, v2;    // tool velocity [m/s]
  double xd1, xd2;  // commanded point [m]
  double M1, M2, B1, B2, K1, K2;
  double F1, F2;   // force of the workpiece on the tool [N]
  double surface;  // current surface height s under the tool [m]
};

using Trace = std::vector<TraceRow>;

// The memory one pass writes: its evolving surface and its samples, one per
// control instant. Sized on first use; reused by the passes that follow.
struct PassBuffers {
  std::vector<double> surface;
  std::vector<double> sample_x2, sample_f1, sample_f2;
};

// The most passes evaluate_lanes() steps at once on one thread.
inline constexpr int kMaxLanes = 8;

// Per-thread scratch space: the buffers of up to kMaxLanes passes at once.
// After evaluate() the first holds the pass's final surface.
class Workspace {
 public:
  std::span<const double> surface() const { return lanes_[0].surface; }
  PassBuffers& lane(int i) { return lanes_[i]; }

 private:
  std::array<PassBuffers, kMaxLanes> lanes_;
};

// Simulates one pass of `genes` on `c` and scores it. `c` must have been made
// with the model's settings. When `trace` is given it receives one row per
// control instant.
EvaluationResult evaluate(const Model& model, const Genes& genes, const Case& c, Workspace& ws,
                          Trace* trace = nullptr);

// One evaluation for evaluate_lanes(): the chromosome, the case (made with the
// model's settings), where its result goes, the task source's own number for
// it (evaluate_lanes() only hands it back with the finished pass), and the
// model of the case's workpiece when it has settings of its own.
struct PassTask {
  const Genes* genes = nullptr;
  const Case* c = nullptr;
  EvaluationResult* result = nullptr;
  long id = 0;
  const Model* model = nullptr;  // null: evaluate_lanes()'s model
};

// Fills `task` with the next evaluation to run; false when there is none
// (the lane then ends). Called once per pass, outside the physics loop, with
// the lane's last task in `task`: empty for the lane's first call, else the
// pass that has just ended, its result written.
using NextPass = std::function<bool(PassTask&)>;

// Runs every evaluation `next` hands out, `lanes` (1..kMaxLanes) at a time
// in lockstep on this thread: the lanes step each control period together,
// one physics step of each in turn, so that the processor overlaps their
// chains of dependent operations. Each lane ends on its own (past the line,
// failed, too slow); it is scored and takes the next task at the next control
// instant, so it idles at most one period, never until the last pass ends.
// Every result is bit-identical to evaluate() of the same task.
// A task's own model must step as `model` does (the same steps per control
// period): the settings a workpiece may have of its own leave the timing
// alone. Throws std::invalid_argument unless `lanes` is 1..kMaxLanes;
// evaluate_lanes() checks it, and so can a caller before it starts threads
// that call it.
void check_lanes(int lanes);

void evaluate_lanes(const Model& model, int lanes, Workspace& ws, const NextPass& next);

}  // namespace deburr
