// The tool-workpiece interaction of one physics step (SPEC 3): which surface
// cells the tool covers, the normal force and stick-slip friction, and
// material removal. Inline: these run in the simulator's inner loop.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "burr_case.hpp"
#include "settings.hpp"

namespace deburr {

// The grid cells under the tool: centres within w/2 of x2, clipped to the grid.
struct Footprint {
  int first = 0;
  int last = -1;
  bool empty() const { return first > last; }
};

inline bool footprint_covers(const Grid& g, int i, double x2) {
  return std::abs(g.centre(i) - x2) <= g.w / 2;
}

// The footprint of a tool at x2; empty for a non-finite x2 or off the grid.
inline Footprint footprint(const Grid& g, double x2) {
  if (!std::isfinite(x2)) return {};
  // The closed-form range is exact up to rounding; one step of correction at
  // each end makes it agree with the defining test footprint_covers().
  const double half = g.w / 2;
  const double inverse_dx = 1 / g.dx;
  const double lo = std::ceil((x2 - half) * inverse_dx - 0.5);
  const double hi = std::floor((x2 + half) * inverse_dx - 0.5);
  Footprint fp{static_cast<int>(std::clamp(lo, 0.0, double(g.cells))),
               static_cast<int>(std::clamp(hi, -1.0, double(g.cells - 1)))};
  if (fp.first > 0 && footprint_covers(g, fp.first - 1, x2)) {
    --fp.first;
  } else if (fp.first < g.cells && !footprint_covers(g, fp.first, x2)) {
    ++fp.first;
  }
  if (fp.last + 1 < g.cells && footprint_covers(g, fp.last + 1, x2)) {
    ++fp.last;
  } else if (fp.last >= 0 && !footprint_covers(g, fp.last, x2)) {
    --fp.last;
  }
  return fp;
}

// Whether `fp` is still the footprint of a tool at x2: the tool moves about a
// micrometre per physics step, so the footprint changes only every hundred
// steps or so, and four tests are cheaper than computing it again.
inline bool footprint_holds(const Grid& g, Footprint fp, double x2) {
  return !fp.empty() && footprint_covers(g, fp.first, x2) && footprint_covers(g, fp.last, x2) &&
         (fp.first == 0 || !footprint_covers(g, fp.first - 1, x2)) &&
         (fp.last == g.cells - 1 || !footprint_covers(g, fp.last + 1, x2));
}

// A footprint with the interval of x2 over which it certainly stays the same.
// Inside the interval no test is needed; near its ends (within a margin far
// above any rounding) footprint_holds() decides exactly.
struct TrackedFootprint {
  Footprint fp;
  double sure_lo = 0;
  double sure_hi = -1;  // empty interval: always test
};

inline TrackedFootprint track_footprint(const Grid& g, double x2) {
  TrackedFootprint t{footprint(g, x2)};
  if (t.fp.empty()) return t;
  constexpr double margin = 1e-12;  // metres; rounding here is below 1e-15
  const double half = g.w / 2;
  double lo = g.centre(t.fp.last) - half;   // the last cell stays covered
  double hi = g.centre(t.fp.first) + half;  // the first cell stays covered
  if (t.fp.first > 0) lo = std::max(lo, g.centre(t.fp.first - 1) + half);
  if (t.fp.last < g.cells - 1) hi = std::min(hi, g.centre(t.fp.last + 1) - half);
  t.sure_lo = lo + margin;
  t.sure_hi = hi - margin;
  return t;
}

// Whether `t` is still the footprint of a tool at x2.
inline bool footprint_still_holds(const Grid& g, const TrackedFootprint& t, double x2) {
  return (x2 > t.sure_lo && x2 < t.sure_hi) || footprint_holds(g, t.fp, x2);
}

// The lowest surface height over the footprint (+inf when it is empty).
inline double lowest(std::span<const double> surface, Footprint fp) {
  double low = std::numeric_limits<double>::infinity();
  for (int i = fp.first; i <= fp.last; ++i) low = std::min(low, surface[i]);
  return low;
}

// The workpiece's force on the tool, and the friction anchor after the step.
struct ContactForces {
  double f1 = 0;
  double f2 = 0;
  double anchor = 0;
};

// Forces on a tool at x with velocity v over a footprint whose lowest surface
// is `surface_low`. In contact (penetration > 0) the normal force is a
// one-sided spring-damper and friction a stick-slip spring from the anchor;
// out of contact both are 0 and the anchor follows the tool.
inline ContactForces contact_forces(const Settings& s, Footprint fp, double surface_low,
                                    const Eigen::Array2d& x, const Eigen::Array2d& v,
                                    double anchor) {
  const double depth = x[0] - surface_low;
  if (fp.empty() || !(depth > 0)) return {0, 0, x[1]};
  ContactForces c{-std::max(0.0, s.Ke1 * depth + s.Be1 * v[0]), 0, anchor};
  const double stick_limit = s.C_fri * std::abs(c.f1);
  const double stretch = x[1] - c.anchor;
  if (s.Ke2 * std::abs(stretch) > stick_limit) {
    c.anchor = x[1] - (stretch > 0 ? 1.0 : -1.0) * stick_limit / s.Ke2;  // slip
  }
  c.f2 = -s.Ke2 * (x[1] - c.anchor) - s.Be2 * v[1];
  return c;
}

// How much one physics step raises the surface: dt kb |F1| / (|v2| + sigma),
// with dt kb given (it is the same at every step).
inline double removal_growth(double dt_kb, double sigma, double f1, double v2) {
  return dt_kb * std::abs(f1) / (std::abs(v2) + sigma);
}

// One cell's height after a step that removes `growth` (> 0) under a tool at
// x1: raised by growth if below x1, never past it. Written as max(h, min(x1,
// h + growth)), which is "h < x1 ? min(h + growth, x1) : h" for every h, x1
// (a NaN x1 leaves h as it is), without a branch, so the compiler can raise
// two cells per instruction.
inline double raised(double height, double x1, double growth) {
  return std::max(height, std::min(x1, height + growth));
}

// Raises every footprint cell below x1 by `growth`, never past x1, and
// returns the footprint's new lowest height, given its lowest height `low`
// before. raised() is non-decreasing in the height, so the lowest raised
// cell is the raised lowest one: raised(low) is exactly the minimum over the
// raised cells, and the cells need no reading back (it keeps them off the
// step's chain of dependent operations).
inline double remove_material(std::span<double> surface, Footprint fp, double x1, double growth,
                              double low) {
  for (int i = fp.first; i <= fp.last; ++i) surface[i] = raised(surface[i], x1, growth);
  return raised(low, x1, growth);  // +inf stays +inf for an empty footprint
}

}  // namespace deburr
