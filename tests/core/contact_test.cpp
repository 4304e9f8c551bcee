#include "core/contact.hpp"

#include <gtest/gtest.h>

#include <random>

namespace deburr {
namespace {

using Eigen::Array2d;

class Contact : public ::testing::Test {
 protected:
  Settings s;  // Ke1 = Ke2 = 1e4, Be1 = Be2 = 0.5, C_fri = 0.3
  Grid grid{s};
  Footprint fp = footprint(grid, 0.01);
};

TEST_F(Contact, FootprintMatchesItsDefinitionEverywhere) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> position(-0.002, 0.053);
  std::vector<double> probes;
  for (int i = 0; i < 20000; ++i) probes.push_back(position(random));
  for (int i = 0; i < 520; ++i) probes.push_back(i * s.dx);                  // cell edges
  for (int i = 0; i < 520; ++i) probes.push_back(grid.centre(i) + s.w / 2);  // tool edges
  for (double x2 : probes) {
    Footprint got = footprint(grid, x2);
    int first = grid.cells, last = -1;
    for (int i = 0; i < grid.cells; ++i) {
      if (footprint_covers(grid, i, x2)) {
        first = std::min(first, i);
        last = std::max(last, i);
      }
    }
    if (last < 0) {
      EXPECT_TRUE(got.empty()) << x2;
    } else {
      EXPECT_EQ(got.first, first) << x2;
      EXPECT_EQ(got.last, last) << x2;
    }
  }
}

TEST_F(Contact, AFootprintHoldsExactlyWhileItIsStillTheFootprint) {
  std::mt19937_64 random(9);
  std::uniform_real_distribution<double> position(-0.002, 0.053), step(-2e-4, 2e-4);
  for (int i = 0; i < 20000; ++i) {
    const double a = position(random), b = a + step(random);
    const Footprint at_a = footprint(grid, a), at_b = footprint(grid, b);
    const bool same = at_a.first == at_b.first && at_a.last == at_b.last;
    if (!at_a.empty()) {
      EXPECT_EQ(footprint_holds(grid, at_a, b), same) << a << " -> " << b;
      EXPECT_EQ(footprint_still_holds(grid, track_footprint(grid, a), b), same) << a << " -> " << b;
    }
  }
}

TEST_F(Contact, TheSureIntervalIsInsideTheExactOne) {
  for (int i = 0; i < 520; ++i) {
    for (double x2 : {i * s.dx, grid.centre(i % grid.cells) + s.w / 2, i * s.dx + 3.3e-6}) {
      const TrackedFootprint t = track_footprint(grid, x2);
      if (t.fp.empty()) continue;
      for (double probe : {t.sure_lo + 1e-13, t.sure_hi - 1e-13, (t.sure_lo + t.sure_hi) / 2}) {
        if (probe > t.sure_lo && probe < t.sure_hi) {
          EXPECT_TRUE(footprint_holds(grid, t.fp, probe)) << x2 << " probe " << probe;
        }
      }
    }
  }
}

TEST_F(Contact, FootprintAtTheStartAndOffTheGrid) {
  Footprint start = footprint(grid, 0.0);  // centres 0.5 dx .. 4.5 dx
  EXPECT_EQ(start.first, 0);
  EXPECT_EQ(start.last, 4);
  EXPECT_EQ(fp.first, 95);  // x2 = 0.01: centres 95.5 dx .. 104.5 dx
  EXPECT_EQ(fp.last, 104);
  EXPECT_TRUE(footprint(grid, std::nan("")).empty());
  EXPECT_TRUE(footprint(grid, INFINITY).empty());
  EXPECT_TRUE(footprint(grid, 1e300).empty());
  EXPECT_TRUE(footprint(grid, -1.0).empty());
}

TEST_F(Contact, NormalForceIsAOneSidedSpringDamper) {
  ContactForces c = contact_forces(s, fp, 0.4, Array2d(0.401, 0.01), Array2d(0, 0), 0.01);
  EXPECT_NEAR(c.f1, -10.0, 1e-9);  // Ke1 * 1 mm
  c = contact_forces(s, fp, 0.4, Array2d(0.401, 0.01), Array2d(0.2, 0), 0.01);
  EXPECT_NEAR(c.f1, -10.1, 1e-9);  // + Be1 * 0.2 m/s
  // Pulling away faster than the spring pushes: the workpiece does not pull.
  c = contact_forces(s, fp, 0.4, Array2d(0.401, 0.01), Array2d(-30, 0.02), 0.01);
  EXPECT_EQ(c.f1, 0.0);
}

TEST_F(Contact, OutOfContactNoForceAndTheAnchorFollows) {
  ContactForces c = contact_forces(s, fp, 0.4, Array2d(0.399, 0.0123), Array2d(1, 1), 0.005);
  EXPECT_EQ(c.f1, 0.0);
  EXPECT_EQ(c.f2, 0.0);
  EXPECT_EQ(c.anchor, 0.0123);
  // Exactly touching is not contact either.
  c = contact_forces(s, fp, 0.4, Array2d(0.4, 0.0123), Array2d(1, 1), 0.005);
  EXPECT_EQ(c.f1, 0.0);
  EXPECT_EQ(c.anchor, 0.0123);
}

TEST_F(Contact, FrictionSticksBelowTheCoulombLimit) {
  // |F1| = 10 N, limit 3 N; the spring is stretched 0.1 mm: 1 N.
  ContactForces c = contact_forces(s, fp, 0.4, Array2d(0.401, 0.0101), Array2d(0, 0.02), 0.01);
  EXPECT_EQ(c.anchor, 0.01);
  EXPECT_NEAR(c.f2, -1.0 - 0.5 * 0.02, 1e-9);
}

TEST_F(Contact, FrictionSlipsAboveTheLimitBothWays) {
  // Stretched 1 mm forwards (10 N > 3 N): the anchor slides to 0.3 mm behind.
  ContactForces c = contact_forces(s, fp, 0.4, Array2d(0.401, 0.011), Array2d(0, 0.02), 0.01);
  EXPECT_NEAR(c.anchor, 0.0107, 1e-12);
  EXPECT_NEAR(c.f2, -3.0 - 0.5 * 0.02, 1e-9);
  // Stretched 1 mm backwards.
  c = contact_forces(s, fp, 0.4, Array2d(0.401, 0.009), Array2d(0, -0.02), 0.01);
  EXPECT_NEAR(c.anchor, 0.0093, 1e-12);
  EXPECT_NEAR(c.f2, 3.0 + 0.5 * 0.02, 1e-9);
}

TEST_F(Contact, RemovalRaisesCellsBelowTheToolButNeverPastIt) {
  const double growth = removal_growth(s.dt * s.kb, s.sigma, -10, 0.01);
  EXPECT_NEAR(growth, 1e-4 * 5e-4 * 10 / 0.011, 1e-20);  // 4.545e-7 m
  std::vector<double> surface = {0.3995, 0.4009999, 0.401, 0.402};
  double low = remove_material(surface, Footprint{0, 3}, 0.401, growth, lowest(surface, {0, 3}));
  EXPECT_DOUBLE_EQ(surface[0], 0.3995 + growth);
  EXPECT_EQ(surface[1], 0.401);  // capped at the tool
  EXPECT_EQ(surface[2], 0.401);  // at the tool: untouched
  EXPECT_EQ(surface[3], 0.402);  // above the tool: untouched
  EXPECT_EQ(low, surface[0]);
  // Cells outside the footprint are untouched.
  std::vector<double> other = {0.39, 0.39, 0.39};
  remove_material(other, Footprint{1, 1}, 0.401, growth, 0.39);
  EXPECT_EQ(other[0], 0.39);
  EXPECT_EQ(other[2], 0.39);
}

}  // namespace
}  // namespace deburr
