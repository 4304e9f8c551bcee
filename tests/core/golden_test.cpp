// Single evaluations of golden/reference-results.json, made by an independent
// implementation of SPEC.md: Table-1 and random chromosomes on built-in cases
// and measured profiles, under both objectives.
#include <gtest/gtest.h>

#include "core/genes_file.hpp"
#include "core/simulator.hpp"
#include "support/golden.hpp"
#include "support/test_data.hpp"

namespace deburr {
namespace {

void expect_matches(const EvaluationResult& r, const nlohmann::json& expected,
                    const std::string& what) {
  EXPECT_EQ(r.count, expected["count"].get<int>()) << what;
  EXPECT_EQ(enum_name(r.fail_reason), expected["fail_reason"].get<std::string>()) << what;
  const std::pair<const char*, double> ten_digits[] = {{"score", r.score},
                                                       {"score1", r.score1},
                                                       {"score2", r.score2},
                                                       {"part1", r.position_part},
                                                       {"part2", r.force_part},
                                                       {"time_term", r.time_term},
                                                       {"q", r.q}};
  for (auto [name, value] : ten_digits) {
    test::expect_printed(value, expected[name].get<double>(), 10, what + " " + name);
  }
  const std::pair<const char*, double> six_digits[] = {{"max_abs_f1", r.max_abs_f1},
                                                       {"max_abs_f2", r.max_abs_f2},
                                                       {"max_gouge", r.max_gouge},
                                                       {"max_burr_left", r.max_burr_left},
                                                       {"removed_frac", r.removed_frac}};
  for (auto [name, value] : six_digits) {
    test::expect_printed(value, expected[name].get<double>(), 6, what + " " + name);
  }
}

// The case of an entry: a built-in `case` or a `profile` relative to the golden folder.
Case entry_case(const nlohmann::json& entry, const Settings& settings) {
  if (entry.contains("profile")) {
    return load_profile_case(test::data_path("golden/" + entry["profile"].get<std::string>()),
                             settings);
  }
  return make_builtin_case(entry["case"].get<std::string>(), settings);
}

EvaluationResult evaluate_entry(const nlohmann::json& entry, const Genes& genes) {
  Settings settings;
  for (const auto& assignment : entry["set"]) {
    apply_assignment(settings, assignment.get<std::string>());
  }
  const Model model(settings);
  const Case c = entry_case(entry, settings);
  Workspace ws;
  return evaluate(model, genes, c, ws);
}

std::string label(const nlohmann::json& entry) {
  return (entry.contains("profile") ? entry["profile"] : entry["case"]).get<std::string>() + " " +
         entry["set"].dump();
}

// One test per entry: simulate has 15 (Table-1 chromosomes on the built-in
// cases under both objectives and with changed settings, and on the three
// measured profiles), simulate_random_genes 32 (16 chromosomes under both).
constexpr int kSimulateEntries = 15;
constexpr int kRandomEntries = 32;

class GoldenTableOne : public ::testing::TestWithParam<int> {};

TEST_P(GoldenTableOne, MatchesTheReference) {
  const nlohmann::json entry = test::golden_results()["simulate"][GetParam()];
  const int n = entry["table1"].get<int>();
  expect_matches(evaluate_entry(entry, table1_chromosome(n - 1)), entry["result"],
                 label(entry) + " table1 " + std::to_string(n));
}

INSTANTIATE_TEST_SUITE_P(Golden, GoldenTableOne, ::testing::Range(0, kSimulateEntries));

class GoldenRandomGenes : public ::testing::TestWithParam<int> {};

TEST_P(GoldenRandomGenes, MatchesTheReference) {
  const nlohmann::json entry = test::golden_results()["simulate_random_genes"][GetParam()];
  Genes genes{};
  ASSERT_EQ(entry["genes"].size(), static_cast<std::size_t>(kGeneCount));
  for (int i = 0; i < kGeneCount; ++i) genes[i] = entry["genes"][i].get<double>();
  expect_matches(evaluate_entry(entry, genes), entry["result"], label(entry));
}

INSTANTIATE_TEST_SUITE_P(Golden, GoldenRandomGenes, ::testing::Range(0, kRandomEntries));

TEST(GoldenData, EveryEntryIsTestedAndBothObjectivesAndProfilesAreCovered) {
  const nlohmann::json golden = test::golden_results();
  EXPECT_EQ(golden["simulate"].size(), static_cast<std::size_t>(kSimulateEntries));
  EXPECT_EQ(golden["simulate_random_genes"].size(), static_cast<std::size_t>(kRandomEntries));
  int profiles = 0, paper = 0;
  for (const nlohmann::json& entry : golden["simulate"]) {
    profiles += entry.contains("profile");
    paper += entry["set"].dump().find("objective=paper") != std::string::npos;
  }
  EXPECT_EQ(profiles, 3);
  EXPECT_GE(paper, 1);
  EXPECT_LT(paper, kSimulateEntries);
}

}  // namespace
}  // namespace deburr
