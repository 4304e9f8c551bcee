// deburr refine and compare as a user runs them.
#include <gtest/gtest.h>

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

TEST_F(Refine, StoresEveryEvaluationAndTheResult) {
  test::CommandResult r = run_deburr({"refine", "1", "--db", db, "--max-evals", "60"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("refinement 1 MAXEVAL_REACHED"), std::string::npos) << r.out;
  EXPECT_EQ(
      test::sql_value(db, "SELECT count(*) FROM refinement_evaluations WHERE refinement_id = 1"),
      "60");
  EXPECT_EQ(
      test::sql_value(db,
                      "SELECT algorithm || ' ' || start || ' ' || status || ' ' || return_code || "
                      "' ' || evaluations FROM refinements"),
      "LN_BOBYQA best finished MAXEVAL_REACHED 60");
  // It started from the run's best, and best-so-far never falls.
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
