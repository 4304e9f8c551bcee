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
  EXPECT_EQ(fail_reason_name(r.fail_reason), expected["fail_reason"].get<std::string>()) << what;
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

TEST(Golden, TableOneChromosomesOnCasesAndProfiles) {
  const nlohmann::json golden = test::golden_results();
  ASSERT_GE(golden["simulate"].size(), 15u);
  int profiles = 0, paper = 0;
  for (const nlohmann::json& entry : golden["simulate"]) {
    const int n = entry["table1"].get<int>();
    expect_matches(evaluate_entry(entry, table1_chromosome(n - 1)), entry["result"],
                   label(entry) + " table1 " + std::to_string(n));
    profiles += entry.contains("profile");
    paper += entry["set"].dump().find("objective=paper") != std::string::npos;
  }
  EXPECT_GE(profiles, 3);  // measured profiles are covered
  EXPECT_GE(paper, 1);     // and both objectives
  EXPECT_LT(paper, static_cast<int>(golden["simulate"].size()));
}

TEST(Golden, RandomChromosomesUnderBothObjectives) {
  const nlohmann::json golden = test::golden_results();
  ASSERT_GE(golden["simulate_random_genes"].size(), 32u);
  int index = 0;
  for (const nlohmann::json& entry : golden["simulate_random_genes"]) {
    Genes genes{};
    ASSERT_EQ(entry["genes"].size(), static_cast<std::size_t>(kGeneCount));
    for (int i = 0; i < kGeneCount; ++i) genes[i] = entry["genes"][i].get<double>();
    expect_matches(evaluate_entry(entry, genes), entry["result"],
                   "random chromosome " + std::to_string(index++) + " " + label(entry));
  }
}

}  // namespace
}  // namespace deburr
