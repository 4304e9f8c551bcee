#include <gtest/gtest.h>

#include <cmath>

#include "core/simulator.hpp"

namespace deburr {
namespace {

class Failure : public ::testing::Test {
 protected:
  Settings settings;
  Model model{settings};
  Case case1 = make_builtin_case("case1", settings);
  Workspace ws;

  // Table-1 chromosome 1 with genes [first, first + n) changed by `change`.
  template <typename Change>
  Genes modified(int first, int n, Change change) {
    Genes genes = table1_chromosome(0);
    for (int i = first; i < first + n; ++i) genes[i] = change(genes[i]);
    return genes;
  }
  static constexpr int kX1d = 27, kX1dGenes = 4, kX2d = 31, kX2dGenes = 3;
};

void expect_zero_score(const EvaluationResult& r) {
  EXPECT_EQ(r.score, 0);
  EXPECT_EQ(r.score1, 0);
  EXPECT_EQ(r.score2, 0);
  EXPECT_EQ(r.position_part, 0);
  EXPECT_EQ(r.force_part, 0);
  EXPECT_EQ(r.time_term, 0);
}

TEST_F(Failure, PushingTheCommandInTooFarHitsTheForceLimit) {
  EvaluationResult r =
      evaluate(model, modified(kX1d, kX1dGenes, [](double g) { return g + 30; }), case1, ws);
  EXPECT_EQ(r.fail_reason, FailReason::force_limit);
  EXPECT_GT(r.max_abs_f1, settings.F_tol);
  expect_zero_score(r);
}

TEST_F(Failure, NeverMovingAlongTheLineIsTooSlow) {
  EvaluationResult r =
      evaluate(model, modified(kX2d, kX2dGenes, [](double) { return 0.0; }), case1, ws);
  EXPECT_EQ(r.fail_reason, FailReason::too_slow);
  EXPECT_EQ(r.count, settings.max_count);
  expect_zero_score(r);
  // Regions 2 and 3 below 0 are never reached while region 1 holds still.
  Genes genes = table1_chromosome(0);
  genes[kX2d] = 0;
  genes[kX2d + 1] = -1;
  genes[kX2d + 2] = -5;
  EXPECT_EQ(evaluate(model, genes, case1, ws).fail_reason, FailReason::too_slow);
}

TEST_F(Failure, BackingOffTheStartOfTheLineIsUnstable) {
  // A negative region-1 consequent walks the command backwards; SPEC 4 calls
  // x2 < -0.01 unstable.
  EvaluationResult r =
      evaluate(model, modified(kX2d, kX2dGenes, [](double) { return -1.0; }), case1, ws);
  EXPECT_EQ(r.fail_reason, FailReason::unstable);
  expect_zero_score(r);
}

TEST_F(Failure, PullingTheCommandAwayIsUnstable) {
  EvaluationResult r =
      evaluate(model, modified(kX1d, kX1dGenes, [](double) { return -100.0; }), case1, ws);
  EXPECT_EQ(r.fail_reason, FailReason::unstable);
  EXPECT_GT(r.count, 0);
  EXPECT_LT(r.count, settings.max_count);
  expect_zero_score(r);
}

TEST_F(Failure, FailedPassStillReportsTheSurfaceAsItWas) {
  EvaluationResult r =
      evaluate(model, modified(kX2d, kX2dGenes, [](double) { return 0.0; }), case1, ws);
  ASSERT_TRUE(r.failed());
  // The tool never got past the start, so the burr is all there: its highest
  // point is 1.2 mm at most, and well above the flat 1 mm times 0.8.
  EXPECT_GT(r.max_burr_left, 0.8e-3);
  EXPECT_LE(r.max_burr_left, 1.2e-3);
}

TEST(Success, AllTenTableOneChromosomesFinishCaseOneWithAPositiveScore) {
  Settings settings;
  Model model(settings);
  Case c = make_builtin_case("case1", settings);
  Workspace ws;
  for (int n = 0; n < kTable1Count; ++n) {
    EvaluationResult r = evaluate(model, table1_chromosome(n), c, ws);
    EXPECT_EQ(r.fail_reason, FailReason::none) << "chromosome " << n + 1;
    EXPECT_GT(r.score, 0) << "chromosome " << n + 1;
    // The parts from what the result reports, by SPEC 6b: a part weighted
    // wrongly, or missing its q, fails these; the position part is at most
    // W1 / 2 (every cell of the line clean).
    EXPECT_DOUBLE_EQ(r.time_term,
                     (100 - settings.W1 - settings.W2) * std::exp(-settings.p2 * r.count) * r.q);
    EXPECT_DOUBLE_EQ(r.force_part, settings.W2 * r.score2 / (2 * r.count) * r.q);
    EXPECT_GT(r.position_part, 0);
    EXPECT_LE(r.position_part, settings.W1 / 2);
  }
}

TEST(Success, TraceHasOneRowPerControlInstant) {
  Settings settings;
  Model model(settings);
  Case c = make_builtin_case("case2", settings);
  Workspace ws;
  Trace trace;
  EvaluationResult r = evaluate(model, table1_chromosome(0), c, ws, &trace);
  ASSERT_EQ(static_cast<int>(trace.size()), r.count);
  EXPECT_EQ(trace.front().x1, settings.x1_init);
  EXPECT_EQ(trace.front().t, 0);
  EXPECT_LT(trace.back().x2, settings.L);
  for (const TraceRow& row : trace) {
    EXPECT_GE(row.M1, settings.M_min);
    EXPECT_LE(row.K1, settings.K_max);
  }
  // The trace does not change the result.
  EvaluationResult again = evaluate(model, table1_chromosome(0), c, ws);
  EXPECT_EQ(again.score, r.score);
}

}  // namespace
}  // namespace deburr
