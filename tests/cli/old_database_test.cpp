// A results file written by deburr 0.1.0 (schema 2, before the objective
// existed; tests/data/schema2.db: a 3-generation run of 12 on case1, seed 4,
// and one refinement) still reads: its run is a paper run, its q is 1 for a
// pass and 0 for a failure, its burr removed is unknown. Reading leaves the
// file as it was; the next write migrates it and keeps the run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "storage/schema.hpp"
#include "support/run_command.hpp"
#include "support/sql.hpp"
#include "support/test_data.hpp"

namespace deburr {
namespace {

using test::run_deburr;

class OldDatabase : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = test::temp_dir();
    path = dir + "/old.db";
    std::filesystem::copy_file(test::data_path("schema2.db"), path);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }

  nlohmann::json query(const std::vector<std::string>& args) {
    std::vector<std::string> full = args;
    full.insert(full.end(), {"--db", path, "--json"});
    test::CommandResult r = run_deburr(full);
    EXPECT_EQ(r.status, 0) << args[0] << ": " << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }

  std::string dir, path;
};

TEST_F(OldDatabase, ReadsAsPaperRunsAndStaysUnchanged) {
  const std::string before = test::read_file(path);
  ASSERT_EQ(test::sql_value(path, "PRAGMA user_version"), "2");

  const nlohmann::json runs = query({"runs"});
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0]["objective"], "paper");
  EXPECT_EQ(runs[0]["generations"], 4);
  EXPECT_TRUE(runs[0]["best_removed_frac"].is_null());  // not kept before schema 3
  EXPECT_GT(runs[0]["best_max_burr_left"].get<double>(), 0);

  const nlohmann::json show = query({"show", "1"});
  ASSERT_EQ(show["generations"].size(), 4u);
  EXPECT_TRUE(show["generations"][0]["best_removed_frac"].is_null());
  EXPECT_GT(show["generations"][0]["best_max_burr_left"].get<double>(), 0);
  for (const char* figure : {"best_mean_score", "best_min_score", "best_cvar_score"}) {
    EXPECT_TRUE(show["generations"][3][figure].is_null()) << figure;  // not kept before schema 8
  }

  const nlohmann::json best = query({"best", "1"});
  EXPECT_TRUE(best["constraints"].is_null());  // not kept before schema 10
  EXPECT_EQ(best["results"][0]["q"], 1.0);
  EXPECT_TRUE(best["results"][0]["removed_frac"].is_null());
  EXPECT_NEAR(best["fitness"].get<double>(), 24.181784, 1e-6);

  const nlohmann::json exported = query({"export", "1"});
  int failed = 0;
  for (const auto& individual : exported["individuals"]) {
    const nlohmann::json& r = individual["results"][0];
    EXPECT_EQ(r["q"].get<double>(), r["fail_reason"] == "none" ? 1.0 : 0.0);
    failed += r["fail_reason"] != "none";
  }
  EXPECT_EQ(failed, 3);

  // The stored run's own settings: the paper's score, so its rules score as stored.
  const nlohmann::json evaluated = query({"evaluate", "--run", "1", "--cases", "case1"});
  EXPECT_DOUBLE_EQ(evaluated[0]["mean"].get<double>(), best["fitness"].get<double>());

  test::CommandResult text = run_deburr({"show", "1", "--db", path});
  EXPECT_NE(text.out.find("paper objective"), std::string::npos) << text.out;
  // Generation 0's row: its best's case mean, min and cvar are not known.
  EXPECT_NE(text.out.find("\n    0 "), std::string::npos) << text.out;
  const std::string row = text.out.substr(text.out.find("\n    0 ") + 1);
  std::istringstream figures(row.substr(0, row.find('\n')));
  std::vector<std::string> words;
  for (std::string word; figures >> word;) words.push_back(word);
  ASSERT_GE(words.size(), 7u) << row;
  EXPECT_EQ(std::vector<std::string>(words.begin() + 4, words.begin() + 7),
            (std::vector<std::string>{"-", "-", "-"}));
  EXPECT_EQ(test::read_file(path), before);  // reading never migrates
}

TEST_F(OldDatabase, TheNextWriteMigratesItAndKeepsTheOldRun) {
  test::CommandResult r =
      run_deburr({"train", "--db", path, "--generations", "1", "--quiet", "--name", "new"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::sql_value(path, "PRAGMA user_version"), std::to_string(kSchemaVersion));
  EXPECT_EQ(test::sql_value(path, "SELECT group_concat(objective) FROM runs ORDER BY id"),
            "paper,line");
  // Schema 7 has no runs.pid: nothing read it.
  EXPECT_EQ(
      test::sql_value(path, "SELECT count(*) FROM pragma_table_info('runs') WHERE name = 'pid'"),
      "0");
  EXPECT_EQ(test::sql_value(path,
                            "SELECT count(*) FROM results WHERE run_id = 1 AND "
                            "q = (fail_reason = 'none') AND removed_frac IS NULL"),
            "48");
  EXPECT_EQ(test::sql_value(path,
                            "SELECT count(*) FROM results WHERE run_id = 2 AND "
                            "removed_frac IS NULL"),
            "0");
  const nlohmann::json best = query({"best", "1"});
  EXPECT_NEAR(best["fitness"].get<double>(), 24.181784, 1e-6);
  // Schema 8 keeps each generation's best case scores: none for the old
  // run's generations, all three for the new run's.
  EXPECT_EQ(test::sql_value(path,
                            "SELECT count(*) FROM generations WHERE run_id = 1 AND "
                            "best_mean_score IS NULL AND best_min_score IS NULL AND "
                            "best_cvar_score IS NULL"),
            "4");
  EXPECT_EQ(test::sql_value(path,
                            "SELECT count(*) FROM generations WHERE run_id = 2 AND "
                            "best_mean_score = best AND best_min_score = best AND "
                            "best_cvar_score = best"),
            "2");
  const nlohmann::json old_run = query({"show", "1"});
  EXPECT_TRUE(old_run["generations"][0]["best_cvar_score"].is_null());
  const nlohmann::json new_run = query({"show", "2"});
  EXPECT_EQ(new_run["generations"][1]["best_cvar_score"], new_run["generations"][1]["best"]);
  // Schema 9 keeps each individual's standing against its run's
  // constraints: none for either run, which has none.
  EXPECT_EQ(test::sql_value(path,
                            "SELECT count(*) FROM individuals WHERE feasible IS NOT NULL OR "
                            "violation IS NOT NULL OR max_force_miss IS NOT NULL"),
            "0");
  EXPECT_EQ(test::sql_value(path,
                            "SELECT count(*) FROM pragma_table_info('individuals') "
                            "WHERE name IN ('feasible', 'violation', 'burr_left_miss', "
                            "'gouge_miss', 'max_force_miss')"),
            "5");
}

}  // namespace
}  // namespace deburr
