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

// Per-thread scratch space: the evolving surface and the samples of a pass.
// Sized on first use for a model; after evaluate() it holds the pass's final
// surface.
class Workspace {
 public:
  std::span<const double> surface() const { return surface_; }

 private:
  friend EvaluationResult evaluate(const Model&, const Genes&, const Case&, Workspace&, Trace*);
  std::vector<double> surface_;
  std::vector<double> sample_x2_, sample_f1_, sample_f2_;
};

// Simulates one pass of `genes` on `c` and scores it. `c` must have been made
// with the model's settings. When `trace` is given it receives one row per
// control instant.
EvaluationResult evaluate(const Model& model, const Genes& genes, const Case& c, Workspace& ws,
                          Trace* trace = nullptr);

}  // namespace deburr
