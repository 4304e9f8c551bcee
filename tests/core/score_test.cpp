#include "core/score.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/input_error.hpp"

namespace deburr {
namespace {

Settings paper_settings() {
  Settings s;
  s.objective = Objective::paper;
  return s;
}

TEST(Score, PositionTermBranches) {
  const Settings s = paper_settings();  // tol 1e-5, p3_burr = 500, p3_gouge = 200
  EXPECT_EQ(position_term(0.0, s), 1.0);
  EXPECT_EQ(position_term(9.9e-6, s), 1.0);                        // within tolerance above
  EXPECT_EQ(position_term(-9.9e-6, s), 1.0);                       // within tolerance below
  EXPECT_NEAR(position_term(1e-4, s), 0.951229424500714, 1e-15);   // exp(-0.05)
  EXPECT_NEAR(position_term(2e-3, s), 0.367879441171442, 1e-15);   // exp(-1)
  EXPECT_NEAR(position_term(-1e-4, s), -1.02020134002676, 1e-14);  // -exp(0.02)
  EXPECT_NEAR(position_term(-5e-3, s), -2.71828182845905, 1e-14);  // -exp(1)
  // Exactly at the tolerance the line counts as missed (strict).
  EXPECT_LT(position_term(1e-5, s), 1.0);
}

TEST(Score, ForceTerm) {
  Settings s;  // p1 = 0.005, Flmt = -15
  EXPECT_NEAR(force_term(-15, -15, s), 1.0, 1e-15);
  EXPECT_NEAR(force_term(-15, 0, s), 0.324652467358350, 1e-15);  // exp(-1.125)
  EXPECT_NEAR(force_term(-5, 0, s), 0.196911675204194, 1e-15);   // exp(-0.5) exp(-1.125)
}

TEST(Score, PositionTermOfTheLineObjective) {
  Settings s;  // objective line: p3_line = 5000 where burr is left, p3_gouge = 200 where gouged
  EXPECT_EQ(position_term(9.9e-6, s), 1.0);
  EXPECT_NEAR(position_term(2e-4, s), 0.367879441171442, 1e-15);   // exp(-1)
  EXPECT_NEAR(position_term(1e-4, s), 0.606530659712633, 1e-15);   // exp(-0.5)
  EXPECT_NEAR(position_term(-1e-4, s), -1.02020134002676, 1e-14);  // -exp(0.02), as for paper
}

TEST(Score, SmallHandComputedPass) {
  const Settings s = paper_settings();
  Grid grid(s);
  std::vector<double> surface(grid.cells, kDesiredLine);
  surface[0] = kDesiredLine;         // on the line: +1
  surface[1] = kDesiredLine - 1e-4;  // burr left: exp(-0.05)
  surface[2] = kDesiredLine + 1e-4;  // gouge: -exp(0.02)
  surface[3] = kDesiredLine - 5e-6;  // within tolerance: +1
  std::vector<double> x2 = {grid.centre(0), grid.centre(1), grid.centre(2), grid.centre(3)};
  std::vector<double> f1 = {-15, -15, -5, 0};
  std::vector<double> f2 = {-15, 0, 0, -15};
  EvaluationResult r;
  score_pass({x2, f1, f2}, surface, surface, grid, s, r);

  const double score1 = 1 + 0.951229424500714 - 1.02020134002676 + 1;
  const double score2 = 1 + 0.324652467358350 + 0.196911675204194 + 0.324652467358350;
  EXPECT_NEAR(r.score1, score1, 1e-13);
  EXPECT_NEAR(r.score2, score2, 1e-13);
  EXPECT_NEAR(r.position_part, 50 * score1 / 8, 1e-12);
  EXPECT_NEAR(r.force_part, 30 * score2 / 8, 1e-12);
  EXPECT_NEAR(r.time_term, 20 * 0.980198673306755, 1e-12);  // 20 exp(-0.02)
  EXPECT_NEAR(r.score, 50 * score1 / 8 + 30 * score2 / 8 + 20 * 0.980198673306755, 1e-12);
  EXPECT_EQ(r.q, 1.0);
}

// A line of n = 500 cells with 100 cells of 0.2 mm burr, of which the pass
// cleaned 50 to the line and left 50; two samples at -15 N.
TEST(Score, LineObjectiveSamplesTheLineAndWeighsByQ) {
  const Settings s;
  const Grid grid(s);
  std::vector<double> initial(grid.cells, kDesiredLine);
  for (int i = 100; i < 200; ++i) initial[i] = kDesiredLine - 2e-4;
  std::vector<double> final_surface = initial;
  for (int i = 100; i < 150; ++i) final_surface[i] = kDesiredLine;
  final_surface[grid.cells - 1] = kDesiredLine - 1e-3;  // past L: not on the line
  std::vector<double> x2 = {0.01, 0.02}, f1 = {-15, -15}, f2 = {-15, -15};
  EvaluationResult r;
  score_pass({x2, f1, f2}, initial, final_surface, grid, s, r);

  const double e = 0.367879441171442;  // exp(-5000 * 2e-4)
  const double s1 = 450 + 50 * e, s10 = 400 + 100 * e;
  const double m = s1 / 500, m0 = s10 / 500, q = (m - m0) / (1 - m0);
  EXPECT_NEAR(r.score1, s1, 1e-11);
  EXPECT_NEAR(r.q, q, 1e-13);
  EXPECT_NEAR(r.position_part, 50 * s1 / 1000, 1e-12);
  EXPECT_NEAR(r.force_part, 30 * 2.0 / 4 * q, 1e-12);
  EXPECT_NEAR(r.time_term, 20 * std::exp(-0.01) * q, 1e-12);
  EXPECT_NEAR(r.score, r.position_part + r.force_part + r.time_term, 1e-12);

  measure_surface(initial, final_surface, grid, r);
  EXPECT_NEAR(r.removed_frac, 0.5, 1e-12);
  EXPECT_NEAR(r.max_burr_left, 2e-4, 1e-15);
}

// The worst pass the settings allow: every cell gouged by the full 0.05 m of
// the instability window at the largest p3_gouge, on the finest grid's worth
// of samples. Its score is very negative but finite.
TEST(Score, SettingRangesKeepTheScoreFinite) {
  Settings s;
  EXPECT_THROW(apply_setting(s, "p3_gouge", "1e6"), InputError);
  apply_setting(s, "p3_gouge", "1e4");
  const Grid grid(s);
  std::vector<double> initial(grid.cells, kDesiredLine);
  std::vector<double> gouged(grid.cells, kDesiredLine + 0.05);
  std::vector<double> x2(1000, 0.01), f1(1000, 0), f2(1000, 0);
  for (Objective objective : {Objective::line, Objective::paper}) {
    s.objective = objective;
    EvaluationResult r;
    score_pass({x2, f1, f2}, initial, gouged, grid, s, r);
    EXPECT_TRUE(std::isfinite(r.score)) << enum_name(objective);
    EXPECT_LT(r.score, -1e200) << enum_name(objective);
  }
}

// Past the ranges (a Settings built in code is not validated), exp(p3_gouge
// |d|) overflows: the pass fails as non_finite, scoring 0 like every failure.
TEST(Score, AScoreThatIsNotFiniteFailsThePass) {
  Settings s;
  s.p3_gouge = 1e6;
  const Grid grid(s);
  std::vector<double> initial(grid.cells, kDesiredLine - 1e-3);
  std::vector<double> gouged(grid.cells, kDesiredLine + 1e-3);  // exp(1000) = inf
  std::vector<double> x2 = {0.01, 0.02}, f1 = {-15, -15}, f2 = {-15, -15};
  for (Objective objective : {Objective::line, Objective::paper}) {
    s.objective = objective;
    EvaluationResult r;
    score_pass({x2, f1, f2}, initial, gouged, grid, s, r);
    EXPECT_EQ(r.fail_reason, FailReason::non_finite) << enum_name(objective);
    EXPECT_EQ(enum_name(r.fail_reason), "non_finite");
    for (double value :
         {r.score, r.score1, r.score2, r.position_part, r.force_part, r.time_term, r.q}) {
      EXPECT_EQ(value, 0) << enum_name(objective);
    }
  }
}

TEST(Score, QIsClampedAndOneWithoutBurr) {
  const Settings s;
  const Grid grid(s);
  std::vector<double> clean(grid.cells, kDesiredLine);
  std::vector<double> gouged = clean;
  gouged[5] = kDesiredLine + 1e-4;
  std::vector<double> x2 = {0.01}, f1 = {0}, f2 = {0};
  EvaluationResult r;
  score_pass({x2, f1, f2}, clean, clean, grid, s, r);
  EXPECT_EQ(r.q, 1.0);  // m0 = 1: nothing to improve
  measure_surface(clean, clean, grid, r);
  EXPECT_EQ(r.removed_frac, 1.0);

  std::vector<double> burred = clean;
  burred[5] = kDesiredLine - 1e-4;
  score_pass({x2, f1, f2}, burred, gouged, grid, s, r);
  EXPECT_EQ(r.q, 0.0);  // worse than the start: clamped at 0
  EXPECT_EQ(r.force_part, 0.0);
  EXPECT_EQ(r.time_term, 0.0);
}

TEST(Score, SurfaceMeasuresCoverOnlyCellsOnTheLine) {
  Settings s;
  Grid grid(s);
  std::vector<double> surface(grid.cells, kDesiredLine);
  surface[10] = kDesiredLine - 2e-4;
  surface[20] = kDesiredLine + 3e-4;
  surface[grid.cells - 1] = kDesiredLine + 1e-2;  // past L: not measured
  EvaluationResult r;
  measure_surface(surface, surface, grid, r);
  EXPECT_NEAR(r.max_burr_left, 2e-4, 1e-15);
  EXPECT_NEAR(r.max_gouge, 3e-4, 1e-15);
}

}  // namespace
}  // namespace deburr
