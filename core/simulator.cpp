#include "simulator.hpp"

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

#include "contact.hpp"
#include "score.hpp"

namespace deburr {

namespace {

using Eigen::Array2d;

bool unstable(const Array2d& x, const Array2d& v, const ContactForces& c) {
  return !x.allFinite() || !v.allFinite() || !std::isfinite(c.f1) || !std::isfinite(c.f2) ||
         std::abs(x[0] - kDesiredLine) > kInstabilityWindow || x[1] < -0.01;
}

void raise_max(double& max, double value) {
  if (value > max) max = value;
}

}  // namespace

EvaluationResult evaluate(const Model& model, const Genes& genes, const Case& c, Workspace& ws,
                          Trace* trace) {
  const Settings& s = model.settings();
  const Grid& grid = model.grid();
  if (static_cast<int>(c.surface.size()) != grid.cells) {
    throw std::invalid_argument("case '" + c.name + "' was built for another grid");
  }
  ws.surface_.assign(c.surface.begin(), c.surface.end());
  ws.sample_x2_.resize(s.max_count);
  ws.sample_f1_.resize(s.max_count);
  ws.sample_f2_.resize(s.max_count);
  std::span<double> surface = ws.surface_;
  if (trace) trace->clear();

  Array2d x(s.x1_init, s.x2_init), v(0, 0), xd(s.xd1_init, s.xd2_init);
  Array2d M(s.M1, s.M2), B(s.B1, s.B2), K(s.K1, s.K2);
  const Array2d M_min = Array2d::Constant(s.M_min), M_max = Array2d::Constant(s.M_max);
  const Array2d B_min = Array2d::Constant(s.B_min), B_max = Array2d::Constant(s.B_max);
  const Array2d K_min = Array2d::Constant(s.K_min), K_max = Array2d::Constant(s.K_max);
  double anchor = x[1];
  TrackedFootprint under = track_footprint(grid, x[1]);
  double surface_low = lowest(surface, under.fp);

  EvaluationResult result;
  const int steps = model.steps_per_control();
  const double dt_kb = s.dt * s.kb;  // the removal rate's constant prefix
  Array2d damping;                   // 1 + dt B / M, constant over a control period
  int k = 0;
  for (;; ++k) {
    if (x[1] >= grid.L) break;
    if (k >= s.max_count) {
      result.fail_reason = FailReason::too_slow;
      break;
    }
    const ContactForces sample = contact_forces(s, under.fp, surface_low, x, v, anchor);
    ws.sample_x2_[k] = x[1];
    ws.sample_f1_[k] = sample.f1;
    ws.sample_f2_[k] = sample.f2;

    const auto d = model.rules().deltas(genes, xd[0] - x[0], v[1], xd[1] - x[1]);
    M = (M + Array2d(d[0], d[1])).max(M_min).min(M_max);
    B = (B + Array2d(d[2], d[3])).max(B_min).min(B_max);
    K = (K + Array2d(d[4], d[5])).max(K_min).min(K_max);
    xd += Array2d(d[6], d[7]);
    damping = 1.0 + s.dt * B / M;
    if (trace) {
      trace->push_back({k * steps * s.dt, x[0], x[1], v[0], v[1], xd[0], xd[1], M[0], M[1], B[0],
                        B[1], K[0], K[1], sample.f1, sample.f2, surface[grid.cell_under(x[1])]});
    }

    for (int step = 0; step < steps; ++step) {
      const ContactForces f = contact_forces(s, under.fp, surface_low, x, v, anchor);
      anchor = f.anchor;
      raise_max(result.max_abs_f1, std::abs(f.f1));
      raise_max(result.max_abs_f2, std::abs(f.f2));
      if (std::abs(f.f1) > s.F_tol || std::abs(f.f2) > s.F_tol) {
        result.fail_reason = FailReason::force_limit;
        break;
      }
      // Impedance damping taken implicitly, so that large B/M stays stable.
      const Array2d F(f.f1, f.f2);
      v = (v + s.dt * (F - K * (x - xd)) / M) / damping;
      x = x + s.dt * v;
      const bool moved_off = !footprint_still_holds(grid, under, x[1]);
      if (moved_off) under = track_footprint(grid, x[1]);
      const double growth = removal_growth(dt_kb, s.sigma, f.f1, v[1]);
      if (growth > 0) {
        surface_low = remove_material(surface, under.fp, x[0], growth);
      } else if (moved_off) {
        surface_low = lowest(surface, under.fp);  // nothing removed: only the footprint changed
      }
      if (unstable(x, v, f)) {
        result.fail_reason = FailReason::unstable;
        break;
      }
    }
    if (result.failed()) {
      ++k;  // the failing period counts
      break;
    }
  }
  result.count = k;
  if (!result.failed()) {
    const PassSamples samples{std::span(ws.sample_x2_).first(k), std::span(ws.sample_f1_).first(k),
                              std::span(ws.sample_f2_).first(k)};
    score_pass(samples, c.surface, surface, grid, s, result);
  }
  measure_surface(c.surface, surface, grid, result);
  return result;
}

}  // namespace deburr
