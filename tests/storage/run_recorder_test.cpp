// RunRecorder: generations committed in groups, what waits committed when it
// finishes, a full group committed early, and a storage error stopping it.
#include "storage/run_recorder.hpp"

#include <gtest/gtest.h>

#include "support/generations.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"
#include "support/test_clock.hpp"

namespace deburr {
namespace {

class Recorder : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    path = dir + "/runs.db";
    db.emplace(path, Database::Access::write);
    store.emplace(*db, clock);
  }
  void TearDown() override {
    store.reset();
    db.reset();
    TempDirTest::TearDown();
  }
  std::int64_t new_run(const Lease& lease) {
    return store->create_run({"x", "es", "line", 1, "", "{}", {"case1"}, "t", 1}, lease);
  }
  std::string stored() { return test::sql_value(path, "SELECT count(*) FROM generations"); }

  test::TestClock clock;
  std::string path;
  std::optional<Database> db;
  std::optional<RunStore> store;
};

TEST_F(Recorder, WhatWaitsIsCommittedInOneGroupWhenTheRecorderFinishes) {
  const Lease lease = new_lease({});
  const std::int64_t run = new_run(lease);
  RunRecorder recorder(path, run, lease, kMaxCommitInterval, clock);
  for (int gen = 0; gen < 5; ++gen) recorder.add(test::synthetic_generation(gen, 3));
  EXPECT_EQ(stored(), "0");  // the interval is not over
  recorder.finish();
  EXPECT_EQ(stored(), "5");
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM individuals"), "15");
  // One commit, its time shared equally: every generation has the same share,
  // and the shares add up to the writer's time.
  EXPECT_EQ(test::sql_value(path, "SELECT count(DISTINCT store_seconds) FROM generations"), "1");
  EXPECT_NEAR(std::stod(test::sql_value(path, "SELECT sum(store_seconds) FROM generations")),
              recorder.store_seconds(), 1e-9);
}

TEST_F(Recorder, WithoutAnIntervalEveryGenerationIsStoredAndTimed) {
  const Lease lease = new_lease({});
  const std::int64_t run = new_run(lease);
  RunRecorder recorder(path, run, lease, 0, clock);
  for (int gen = 0; gen < 20; ++gen) recorder.add(test::synthetic_generation(gen, 2));
  recorder.finish();
  EXPECT_EQ(stored(), "20");
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM generations WHERE store_seconds > 0"),
            "20");
  EXPECT_NEAR(std::stod(test::sql_value(path, "SELECT sum(store_seconds) FROM generations")),
              recorder.store_seconds(), 1e-9);
}

TEST_F(Recorder, AFullGroupIsCommittedWithoutWaitingForTheInterval) {
  const Lease lease = new_lease({});
  const std::int64_t run = new_run(lease);
  RunRecorder recorder(path, run, lease, kMaxCommitInterval, clock);
  recorder.add(test::synthetic_generation(0, static_cast<int>(kMaxGroupIndividuals)));
  // A generation this large takes a second or more to commit: waited for
  // generously, the wait being no measure of anything.
  EXPECT_TRUE(
      test::wait_for_count(path, "SELECT count(*) FROM generations", 1, std::chrono::seconds(60)));
  recorder.add(test::synthetic_generation(1, 1));
  recorder.finish();
  EXPECT_EQ(stored(), "2");
}

// A storage error (here the lease lost) ends the writer: finish() reports
// it, and neither the generation refused nor a later one is stored.
TEST_F(Recorder, AStorageErrorStopsStoringAndIsRethrown) {
  const Lease lease = new_lease({});
  const std::int64_t run = new_run(lease);
  RunRecorder recorder(path, run, lease, 0, clock);
  recorder.add(test::synthetic_generation(0, 2));
  EXPECT_TRUE(test::wait_for_count(path, "SELECT count(*) FROM generations", 1));
  clock.advance(lease.terms.timeout_seconds);  // the lease expires
  recorder.add(test::synthetic_generation(1, 2));
  EXPECT_THROW(recorder.finish(), LeaseLost);
  EXPECT_THROW(recorder.add(test::synthetic_generation(2, 2)), LeaseLost);
  EXPECT_EQ(stored(), "1");
}

// Each commit's time is the recorder's clock's at the commit.
TEST_F(Recorder, CommitTimesAreByTheRecordersClock) {
  const Lease lease = new_lease({});
  const std::int64_t run = new_run(lease);
  clock.advance(5);
  RunRecorder recorder(path, run, lease, kMaxCommitInterval, clock);
  recorder.add(test::synthetic_generation(0, 1));
  recorder.finish();
  EXPECT_EQ(test::sql_value(path, "SELECT committed_at FROM generations"),
            "2024-01-01T00:00:05.000Z");
}

}  // namespace
}  // namespace deburr
