// Pass: one deburring pass in flight (SPEC 2-4), advanced one control
// period, and within it one physics step, at a time. evaluate() drives one;
// evaluate_lanes() drives several in lockstep on one thread, so that the
// processor overlaps their dependency chains. Both run this same code, so
// every lane's result is bit-identical to a single evaluation. Inline: it is
// the simulator's inner loop.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>

#include "contact.hpp"
#include "model.hpp"
#include "score.hpp"
#include "simulator.hpp"

namespace deburr {

// One pass of a rule base on a case, from the start of the line to its end
// or a failure.
class Pass {
 public:
  // Starts `genes` on `c` (made with the model's settings) in `buffers`.
  // The model, genes, case and buffers must outlive the pass.
  void start(const Model& model, const Genes& genes, const Case& c, PassBuffers& buffers) {
    const Settings& s = model.settings();
    if (static_cast<int>(c.surface.size()) != model.grid().cells) {
      throw std::invalid_argument("case '" + c.name + "' was built for another grid");
    }
    model_ = &model;
    genes_ = &genes;
    case_ = &c;
    buffers_ = &buffers;
    buffers.surface.assign(c.surface.begin(), c.surface.end());
    buffers.sample_x2.resize(s.max_count);
    buffers.sample_f1.resize(s.max_count);
    buffers.sample_f2.resize(s.max_count);
    x_ = {s.x1_init, s.x2_init};
    v_ = {0, 0};
    xd_ = {s.xd1_init, s.xd2_init};
    M_ = {s.M1, s.M2};
    B_ = {s.B1, s.B2};
    K_ = {s.K1, s.K2};
    anchor_ = x_[1];
    under_ = track_footprint(model.grid(), x_[1]);
    surface_low_ = lowest(buffers.surface, under_.fp);
    dt_kb_ = s.dt * s.kb;
    k_ = 0;
    result_ = {};
  }

  // Begins the next control period with its control instant (SPEC 4's end
  // tests, the sample, the rule update; a row of `trace` if given). False if
  // the pass has ended instead: failed, past the line, or too slow.
  bool begin_period(Trace* trace) {
    if (result_.failed() || !control_instant(trace)) return false;
    ++k_;  // a period begun counts, also if it fails
    return true;
  }

  // One physics step of the current period (SPEC 3); false when it fails the
  // pass. Inlined into the lanes' loop, where a call would cost a tenth of
  // the step.
  [[gnu::always_inline]] bool physics_step() {
    const Settings& s = model_->settings();
    const Grid& grid = model_->grid();
    const ContactForces f = contact_forces(s, under_.fp, surface_low_, x_, v_, anchor_);
    anchor_ = f.anchor;
    result_.max_abs_f1 = std::max(result_.max_abs_f1, std::abs(f.f1));
    result_.max_abs_f2 = std::max(result_.max_abs_f2, std::abs(f.f2));
    if (std::abs(f.f1) > s.F_tol || std::abs(f.f2) > s.F_tol) {
      result_.fail_reason = FailReason::force_limit;
      return false;
    }
    // Impedance damping taken implicitly, so that large B/M stays stable.
    const Array2d F(f.f1, f.f2);
    v_ = (v_ + s.dt * (F - K_ * (x_ - xd_)) / M_) / damping_;
    x_ = x_ + s.dt * v_;
    if (!footprint_still_holds(grid, under_, x_[1])) {
      under_ = track_footprint(grid, x_[1]);
      surface_low_ = lowest(buffers_->surface, under_.fp);
    }
    const double growth = removal_growth(dt_kb_, s.sigma, f.f1, v_[1]);
    if (growth > 0) {
      surface_low_ = remove_material(buffers_->surface, under_.fp, x_[0], growth, surface_low_);
    }
    if (!all_finite(x_, v_, F) || std::abs(x_[0] - kDesiredLine) > kInstabilityWindow ||
        x_[1] < -0.01) {
      result_.fail_reason = FailReason::unstable;
      return false;
    }
    return true;
  }

  // The ended pass's result: its count, score and surface measures.
  EvaluationResult finish() {
    const Model& model = *model_;
    result_.count = k_;
    if (!result_.failed()) {
      const PassSamples samples{std::span(buffers_->sample_x2).first(k_),
                                std::span(buffers_->sample_f1).first(k_),
                                std::span(buffers_->sample_f2).first(k_)};
      score_pass(samples, case_->surface, buffers_->surface, model.grid(), model.settings(),
                 result_);
    }
    measure_surface(case_->surface, buffers_->surface, model.grid(), result_);
    return result_;
  }

 private:
  using Array2d = Eigen::Array2d;

  // Whether every coordinate of x, v and the force F is finite: a - a is 0
  // for a finite a and NaN otherwise, and a sum with a NaN is NaN. One test
  // in place of six, on both axes at once.
  static bool all_finite(const Array2d& x, const Array2d& v, const Array2d& F) {
    const Array2d zeros = (x - x) + (v - v) + (F - F);
    return zeros[0] + zeros[1] == 0;
  }

  // SPEC 4's end tests, the sample of the instant, and the rule update.
  bool control_instant(Trace* trace) {
    const Settings& s = model_->settings();
    const Grid& grid = model_->grid();
    if (x_[1] >= grid.L) return false;
    if (k_ >= s.max_count) {
      result_.fail_reason = FailReason::too_slow;
      return false;
    }
    const ContactForces sample = contact_forces(s, under_.fp, surface_low_, x_, v_, anchor_);
    buffers_->sample_x2[k_] = x_[1];
    buffers_->sample_f1[k_] = sample.f1;
    buffers_->sample_f2[k_] = sample.f2;

    const auto d = model_->rules().deltas(*genes_, xd_[0] - x_[0], v_[1], xd_[1] - x_[1]);
    M_ = (M_ + Array2d(d[0], d[1])).max(s.M_min).min(s.M_max);
    B_ = (B_ + Array2d(d[2], d[3])).max(s.B_min).min(s.B_max);
    K_ = (K_ + Array2d(d[4], d[5])).max(s.K_min).min(s.K_max);
    xd_ += Array2d(d[6], d[7]);
    damping_ = 1.0 + s.dt * B_ / M_;  // constant over the period: B and M change only here
    if (trace) {
      trace->push_back({k_ * model_->steps_per_control() * s.dt, x_[0], x_[1], v_[0], v_[1], xd_[0],
                        xd_[1], M_[0], M_[1], B_[0], B_[1], K_[0], K_[1], sample.f1, sample.f2,
                        buffers_->surface[grid.cell_under(x_[1])]});
    }
    return true;
  }

  const Model* model_ = nullptr;
  const Genes* genes_ = nullptr;
  const Case* case_ = nullptr;
  PassBuffers* buffers_ = nullptr;
  Array2d x_, v_, xd_, M_, B_, K_;
  Array2d damping_;  // 1 + dt B / M of the current control period
  double anchor_ = 0;
  double surface_low_ = 0;  // the lowest surface height over under_.fp
  double dt_kb_ = 0;        // the removal rate's constant prefix
  TrackedFootprint under_;
  int k_ = 0;  // control periods begun
  EvaluationResult result_;
};

}  // namespace deburr
