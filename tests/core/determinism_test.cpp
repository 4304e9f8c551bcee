#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "core/simulator.hpp"

namespace deburr {
namespace {

bool bit_identical(const EvaluationResult& a, const EvaluationResult& b) {
  auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  return same(a.score, b.score) && same(a.score1, b.score1) && same(a.score2, b.score2) &&
         same(a.position_part, b.position_part) && same(a.force_part, b.force_part) &&
         same(a.time_term, b.time_term) && a.count == b.count && a.fail_reason == b.fail_reason &&
         same(a.max_abs_f1, b.max_abs_f1) && same(a.max_abs_f2, b.max_abs_f2) &&
         same(a.max_gouge, b.max_gouge) && same(a.max_burr_left, b.max_burr_left);
}

TEST(Determinism, SameInputTwiceInARowIsBitIdentical) {
  Settings settings;
  Model model(settings);
  Case c = make_builtin_case("case3", settings);
  Workspace ws;
  EvaluationResult first = evaluate(model, table1_chromosome(3), c, ws);
  std::vector<double> first_surface(ws.surface().begin(), ws.surface().end());
  EvaluationResult second = evaluate(model, table1_chromosome(3), c, ws);
  EXPECT_TRUE(bit_identical(first, second));
  EXPECT_EQ(0, std::memcmp(first_surface.data(), ws.surface().data(),
                           first_surface.size() * sizeof(double)));
}

TEST(Determinism, TwoThreadsAtOnceAgreeWithOneThread) {
  Settings settings;
  const Model model(settings);
  const Case c = make_builtin_case("case2", settings);
  std::vector<EvaluationResult> serial(kTable1Count);
  Workspace ws;
  for (int n = 0; n < kTable1Count; ++n) serial[n] = evaluate(model, table1_chromosome(n), c, ws);

  std::vector<EvaluationResult> parallel(kTable1Count);
  auto worker = [&](int offset) {
    Workspace own;
    for (int n = offset; n < kTable1Count; n += 2) {
      parallel[n] = evaluate(model, table1_chromosome(n), c, own);
    }
  };
  std::thread a(worker, 0), b(worker, 1);
  a.join();
  b.join();
  for (int n = 0; n < kTable1Count; ++n) {
    EXPECT_TRUE(bit_identical(serial[n], parallel[n])) << "chromosome " << n + 1;
  }
}

}  // namespace
}  // namespace deburr
