#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "core/simulator.hpp"
#include "support/same_result.hpp"

namespace deburr {
namespace {

TEST(Determinism, SameInputTwiceInARowIsBitIdentical) {
  Settings settings;
  Model model(settings);
  Case c = make_builtin_case("case3", settings);
  Workspace ws;
  EvaluationResult first = evaluate(model, table1_chromosome(3), c, ws);
  std::vector<double> first_surface(ws.surface().begin(), ws.surface().end());
  EvaluationResult second = evaluate(model, table1_chromosome(3), c, ws);
  EXPECT_TRUE(same_result(first, second));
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
    EXPECT_TRUE(same_result(serial[n], parallel[n])) << "chromosome " << n + 1;
  }
}

}  // namespace
}  // namespace deburr
