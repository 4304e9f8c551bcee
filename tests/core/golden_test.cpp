// The reference results of an independent implementation of SPEC.md.
#include <gtest/gtest.h>

#include <cmath>

#include "core/simulator.hpp"
#include "support/shared_files.hpp"

namespace deburr {
namespace {

// Half a unit in the last of `digits` significant digits of `printed`, plus
// a hair for the reference's own rounding.
double printed_tolerance(double printed, int digits) {
  if (printed == 0) return 1e-15;
  double unit = std::pow(10.0, std::floor(std::log10(std::abs(printed))) - digits + 1);
  return 0.5 * unit + 1e-12 * std::abs(printed);
}

void expect_matches(const EvaluationResult& r, const nlohmann::json& expected,
                    const std::string& what) {
  EXPECT_EQ(r.count, expected["count"].get<int>()) << what;
  EXPECT_EQ(fail_reason_name(r.fail_reason), expected["fail_reason"].get<std::string>()) << what;
  const std::pair<const char*, double> ten_digits[] = {
      {"score", r.score}, {"score1", r.score1}, {"score2", r.score2}, {"time_term", r.time_term}};
  for (auto [name, value] : ten_digits) {
    double printed = expected[name].get<double>();
    EXPECT_NEAR(value, printed, printed_tolerance(printed, 10)) << what << " " << name;
  }
  const std::pair<const char*, double> six_digits[] = {{"max_abs_f1", r.max_abs_f1},
                                                       {"max_abs_f2", r.max_abs_f2},
                                                       {"max_gouge", r.max_gouge},
                                                       {"max_burr_left", r.max_burr_left}};
  for (auto [name, value] : six_digits) {
    double printed = expected[name].get<double>();
    EXPECT_NEAR(value, printed, printed_tolerance(printed, 6)) << what << " " << name;
  }
}

class Golden : public ::testing::Test {
 protected:
  void SetUp() override {
    std::optional<nlohmann::json> found = test::golden_results();
    if (!found) GTEST_SKIP() << "no ../shared/golden/reference-results.json";
    golden = *found;
  }
  nlohmann::json golden;
};

TEST_F(Golden, SimulateEntries) {
  ASSERT_FALSE(golden["simulate"].empty());
  for (const nlohmann::json& entry : golden["simulate"]) {
    Settings settings;
    for (const auto& assignment : entry["set"]) {
      apply_assignment(settings, assignment.get<std::string>());
    }
    Model model(settings);
    Case c = make_builtin_case(entry["case"].get<std::string>(), settings);
    Workspace ws;
    int n = entry["table1"].get<int>();
    EvaluationResult r = evaluate(model, table1_chromosome(n - 1), c, ws);
    expect_matches(r, entry["result"],
                   c.name + " table1 " + std::to_string(n) + " " + entry["set"].dump());
  }
}

TEST_F(Golden, RandomChromosomes) {
  ASSERT_FALSE(golden["simulate_random_genes"].empty());
  Settings settings;
  Model model(settings);
  int index = 0;
  for (const nlohmann::json& entry : golden["simulate_random_genes"]) {
    Case c = make_builtin_case(entry["case"].get<std::string>(), settings);
    Genes genes{};
    ASSERT_EQ(entry["genes"].size(), static_cast<std::size_t>(kGeneCount));
    for (int i = 0; i < kGeneCount; ++i) genes[i] = entry["genes"][i].get<double>();
    Workspace ws;
    expect_matches(evaluate(model, genes, c, ws), entry["result"],
                   "random chromosome " + std::to_string(index++));
  }
}

}  // namespace
}  // namespace deburr
