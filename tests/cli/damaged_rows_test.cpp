// A results file with a row damaged by hand (edited with sqlite3, say): the
// commands that list it still list every row, and say what is wrong with
// the damaged one.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/run_command.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"

namespace deburr {
namespace {

using test::run_deburr;

class DamagedRows : public test::TempDirTest {
 protected:
  std::string db() const { return dir + "/queue.db"; }

  // What `command` prints on the file as JSON; null, and a failure, if it fails.
  nlohmann::json json_of(std::vector<std::string> command) const {
    command.insert(command.end(), {"--db", db(), "--json"});
    const test::CommandResult r = run_deburr(command);
    EXPECT_EQ(r.status, 0) << command[0] << ": " << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }
};

// A job whose stored JSON is malformed is listed with its state and why it
// cannot run; the jobs beside it are listed as they are, and it can be
// cancelled.
TEST_F(DamagedRows, AJobWhoseStoredJsonIsMalformedIsListedWithItsReason) {
  test::write_file(dir + "/job.toml", "[stop]\nmax_generations = 3\n");
  ASSERT_EQ(run_deburr({"submit", dir + "/job.toml", "--seeds", "1-2", "--db", db()}).status, 0);
  test::sql_exec(db(), "UPDATE jobs SET job_resolved = '{\"name\": ' WHERE id = 2");

  const test::CommandResult listed = run_deburr({"jobs", "--db", db(), "--json"});
  ASSERT_EQ(listed.status, 0) << listed.err;
  const nlohmann::json jobs = nlohmann::json::parse(listed.out);
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0]["reason"], "");
  EXPECT_EQ(jobs[0]["max_generations"], 3);
  EXPECT_EQ(jobs[1]["id"], 2);
  EXPECT_EQ(jobs[1]["state"], "queued");
  EXPECT_EQ(jobs[1]["reason"], "the queued job is not valid: it is not JSON");

  const test::CommandResult table = run_deburr({"jobs", "--db", db()});
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("the queued job is not valid: it is not JSON"), std::string::npos)
      << table.out;

  const test::CommandResult cancelled = run_deburr({"cancel", "2", "--db", db()});
  ASSERT_EQ(cancelled.status, 0) << cancelled.err;
  EXPECT_EQ(test::sql_value(db(), "SELECT state FROM jobs WHERE id = 2"), "cancelled");
}

// Text stored as bytes that are not UTF-8 (written by another program, or
// cast from a BLOB) is listed with each invalid byte shown as U+FFFD, in
// every JSON output, rather than failing the whole listing.
TEST_F(DamagedRows, TextThatIsNotUtf8IsListedWithItsInvalidBytesReplaced) {
  for (int run = 1; run <= 2; ++run) {
    const std::vector<std::string> train = {"train", "--db",         db(), "--generations",
                                            "1",     "--population", "4",  "-q"};
    ASSERT_EQ(run_deburr(train).status, 0);
  }
  test::write_file(dir + "/job.toml", "[stop]\nmax_generations = 3\n");
  ASSERT_EQ(run_deburr({"submit", dir + "/job.toml", "--db", db()}).status, 0);
  test::sql_exec(
      db(),
      "UPDATE runs SET name = CAST(x'61ff62' AS TEXT), stop_reason = CAST(x'61ff62' "
      "AS TEXT), started_at = CAST(x'61ff62' AS TEXT) WHERE id = 1; "
      "UPDATE runs SET name = x'ff00fe' WHERE id = 2; "
      "UPDATE jobs SET name = CAST(x'61ff62' AS TEXT), reason = CAST(x'61ff62' AS TEXT)");
  const std::string replaced = "a\uFFFDb";  // the byte 0xff as U+FFFD

  const nlohmann::json listed = json_of({"runs"});
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[0]["name"], replaced);
  EXPECT_EQ(listed[0]["stop_reason"], replaced);
  EXPECT_EQ(listed[0]["started_at"], replaced);
  EXPECT_EQ(listed[1]["name"], "\uFFFD");  // a BLOB's bytes up to its first 0
  EXPECT_EQ(json_of({"show", "1"})["run"]["name"], replaced);
  EXPECT_EQ(json_of({"show", "1", "--gen", "0"})["run"]["name"], replaced);
  EXPECT_EQ(json_of({"export", "1"})["run"]["name"], replaced);
  EXPECT_EQ(json_of({"show", "2"})["run"]["name"], "\uFFFD");
  const nlohmann::json queued = json_of({"jobs"});
  ASSERT_EQ(queued.size(), 1u);
  EXPECT_EQ(queued[0]["name"], replaced);
  EXPECT_EQ(queued[0]["reason"], replaced);
}

// A run whose stored job is malformed still has its best individual: `best`
// prints it, and only its rules, laid out by the job's settings, are refused.
TEST_F(DamagedRows, ARunsBestIsShownWithoutItsRulesWhenItsStoredJobIsMalformed) {
  const std::vector<std::string> train = {"train", "--db",         db(), "--generations",
                                          "1",     "--population", "4",  "-q"};
  ASSERT_EQ(run_deburr(train).status, 0);
  test::sql_exec(db(), "UPDATE runs SET job_resolved = '{\"name\": ' WHERE id = 1");

  const test::CommandResult text = run_deburr({"best", "1", "--db", db()});
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("best fitness"), std::string::npos) << text.out;
  EXPECT_EQ(json_of({"best", "1"})["run"], 1);
  const test::CommandResult rules = run_deburr({"best", "1", "--rules", "--db", db()});
  EXPECT_EQ(rules.status, 2);
  EXPECT_EQ(rules.err, "deburr: error: run 1: the stored job is not valid: it is not JSON\n");
}

}  // namespace
}  // namespace deburr
