// deburr refine and compare as a user runs them.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/run_command.hpp"
#include "support/sql.hpp"

namespace deburr {
namespace {

using test::run_deburr;

class Refine : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = test::temp_dir();
    db = dir + "/r.db";
    ASSERT_EQ(run_deburr({"train", "--db", db, "--generations", "8", "--quiet"}).status, 0);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string dir, db;
};

// refine was silent for seconds even on a terminal, and ended on NLopt's
// raw code: a progress line like train's, and an ending in words (the
// code stays in the JSON and the database).
TEST_F(Refine, OnATerminalAProgressLineShowsTheEvaluationsAndTheEndIsInWords) {
  const test::CommandResult r =
      test::run_deburr_on_terminal({"refine", "1", "--db", db, "--max-evals", "40"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("\revaluation 1/40  best "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\revaluation 40/40  best "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("refinement 1 stopped at its budget (--max-evals): "), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("MAXEVAL_REACHED"), std::string::npos) << r.out;
  // Elsewhere, no progress line.
  const test::CommandResult piped = run_deburr({"refine", "1", "--db", db, "--max-evals", "5"});
  ASSERT_EQ(piped.status, 0) << piped.err;
  EXPECT_EQ(piped.err, "");
  const nlohmann::json json = nlohmann::json::parse(
      run_deburr({"refine", "1", "--db", db, "--max-evals", "5", "--json"}).out);
  EXPECT_EQ(json["return_code"], "MAXEVAL_REACHED");
}

TEST_F(Refine, StoresEveryEvaluationAndTheResult) {
  test::CommandResult r = run_deburr({"refine", "1", "--db", db, "--max-evals", "60"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("refinement 1 stopped at its budget (--max-evals): fitness "),
            std::string::npos)
      << r.out;
  EXPECT_EQ(
      test::sql_value(db, "SELECT count(*) FROM refinement_evaluations WHERE refinement_id = 1"),
      "60");
  EXPECT_EQ(
      test::sql_value(db,
                      "SELECT algorithm || ' ' || start || ' ' || status || ' ' || return_code || "
                      "' ' || evaluations FROM refinements"),
      "LN_BOBYQA best finished MAXEVAL_REACHED 60");
  // It started from the run's best, and best-so-far never falls.
  EXPECT_EQ(
      test::sql_value(db,
                      "SELECT json_extract(start_genes, '$[33]') = (SELECT g34 FROM individuals "
                      "ORDER BY fitness DESC, gen, idx LIMIT 1) FROM refinements"),
      "1");
  EXPECT_EQ(test::sql_value(
                db, "SELECT start_fitness = (SELECT max(best) FROM generations) FROM refinements"),
            "1");
  EXPECT_EQ(
      test::sql_value(db,
                      "SELECT count(*) FROM refinement_evaluations a JOIN refinement_evaluations b "
                      "ON b.evaluation = a.evaluation + 1 WHERE b.best_so_far < a.best_so_far"),
      "0");
  EXPECT_EQ(
      test::sql_value(db,
                      "SELECT best_fitness = (SELECT max(best_so_far) FROM refinement_evaluations) "
                      "FROM refinements"),
      "1");

  ASSERT_EQ(run_deburr({"refine", "1", "--db", db, "--from", "initial", "--algorithm", "GN_ESCH",
                        "--max-evals", "30"})
                .status,
            0);
  test::CommandResult csv = run_deburr({"compare", "1", "--db", db, "--csv"});
  ASSERT_EQ(csv.status, 0) << csv.err;
  EXPECT_EQ(std::count(csv.out.begin(), csv.out.end(), '\n'), 1 + 9 + 60 + 30);
  nlohmann::json json =
      nlohmann::json::parse(run_deburr({"compare", "1", "--db", db, "--json"}).out);
  ASSERT_EQ(json["series"].size(), 3u);
  EXPECT_EQ(json["series"][2]["name"], "refinement 2 GN_ESCH from initial");
  test::CommandResult table = run_deburr({"compare", "1", "--db", db});
  EXPECT_NE(table.out.find("#1: refinement 1 LN_BOBYQA from best"), std::string::npos) << table.out;
}

TEST_F(Refine, FromAGenesFile) {
  const std::string genes = dir + "/g.txt";
  test::write_file(genes,
                   "-2 -1 1 10 20 20 -3 5 10 -8 -5 -2 1 2 13 -1 5 20 -5 -4 1 5 10 12 -1 20 30 -5 "
                   "-3 -1 0 2 0 -5");
  test::CommandResult r = run_deburr(
      {"refine", "1", "--db", db, "--from", genes, "--max-evals", "5", "--algorithm", "LN_COBYLA"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("from " + genes), std::string::npos);
}

TEST_F(Refine, BadInputIsOneLine) {
  for (std::vector<std::string> bad :
       {std::vector<std::string>{"refine", "1", "--db", db, "--algorithm", "LD_MMA"},
        {"refine", "1", "--db", db, "--max-evals", "0"},
        {"refine", "1", "--db", db, "--from", dir + "/none.txt"},
        {"refine", "7", "--db", db},
        {"compare", "1", "--db", db, "--json", "--csv"}}) {
    test::CommandResult r = run_deburr(bad);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_EQ(test::sql_value(db, "SELECT count(*) FROM refinements"), "0");
}

}  // namespace
}  // namespace deburr

namespace deburr {
namespace {

TEST_F(Refine, ExplainRanksRulesAndStatesThem) {
  test::CommandResult r = test::run_deburr({"explain", "1", "--db", db, "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["influence"].size(), 8u + 34u);
  ASSERT_EQ(j["rules"].size(), 34u);
  for (std::size_t k = 1; k < j["influence"].size(); ++k) {
    auto size = [&](std::size_t i) {
      return std::max(std::abs(j["influence"][i]["up"].get<double>()),
                      std::abs(j["influence"][i]["down"].get<double>()));
    };
    EXPECT_GE(size(k - 1), size(k));
  }
  // One entry checked by hand: the best rules with one gene raised by 3.
  const nlohmann::json best =
      nlohmann::json::parse(test::run_deburr({"best", "1", "--db", db, "--json"}).out);
  std::vector<double> genes = best["genes"].get<std::vector<double>>();
  genes[30] = std::min(genes[30] + 3, 100.0);  // X1d rule 4
  std::string text;
  for (double g : genes) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g ", g);
    text += buffer;
  }
  test::write_file(dir + "/up.txt", text);
  const double raised = nlohmann::json::parse(
      test::run_deburr({"simulate", "--genes", dir + "/up.txt", "--json"}).out)["score"];
  for (const nlohmann::json& entry : j["influence"]) {
    if (entry["table"] == "X1d" && entry["rule"] == 4) {
      EXPECT_DOUBLE_EQ(entry["up"].get<double>(), raised - j["fitness"].get<double>());
    }
  }
  EXPECT_EQ(j["rules"][0]["statement"].get<std::string>().rfind("IF e1 < -0.5 mm THEN M1 ", 0), 0u);
  test::CommandResult text_out = test::run_deburr({"explain", "default", "--db", db, "--gen", "0"});
  ASSERT_EQ(text_out.status, 0) << text_out.err;
  EXPECT_NE(text_out.out.find("IF v2 >= 25 mm/s THEN K2"), std::string::npos) << text_out.out;
}

}  // namespace
}  // namespace deburr
