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

}  // namespace
}  // namespace deburr
