// JobQueue on a clock the test moves on: the order jobs are claimed in, a
// job of a worker whose lease expired taken over (and a live one left
// alone), a stale claim's outcome dropped, cancelling, and the times stored.
#include "storage/job_queue.hpp"

#include <gtest/gtest.h>

#include "support/temp_dir_test.hpp"
#include "support/test_clock.hpp"

namespace deburr {
namespace {

class Queue : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    db.emplace(dir + "/queue.db", Database::Access::write);
    queue.emplace(*db, clock);
  }
  void TearDown() override {
    queue.reset();
    db.reset();
    TempDirTest::TearDown();
  }

  // Queues a job named `name` of `priority`; its id.
  std::int64_t submit(const std::string& name, int priority = 0) {
    const NewJob job{name, priority, "", "{}"};
    return queue->submit({&job, 1}).front();
  }

  // The next job a worker holding `lease` claims.
  std::optional<ClaimedJob> claim(const Lease& lease) {
    return queue->claim_next(
        lease, std::nullopt,
        [](const std::string& name, const std::string& resolved, const std::string& given) {
          return NewRun{name, "es", "line", 1, given, resolved, {"case1"}, "t", 1};
        });
  }

  test::TestClock clock;
  std::optional<Database> db;
  std::optional<JobQueue> queue;
};

TEST_F(Queue, TheHighestPriorityIsClaimedFirstAndAmongEqualsTheOldest) {
  submit("low", -1);
  submit("first");
  submit("high", 5);
  submit("second");
  std::vector<std::string> order;
  while (const std::optional<ClaimedJob> claimed = claim(new_lease({}))) {
    order.push_back(claimed->name);
  }
  EXPECT_EQ(order, (std::vector<std::string>{"high", "first", "second", "low"}));
}

TEST_F(Queue, AJobIsTakenOverOnlyOnceItsWorkersLeaseExpired) {
  const std::int64_t id = submit("job");
  const Lease gone = new_lease({});
  const std::optional<ClaimedJob> first = claim(gone);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->attempts, 1);
  EXPECT_FALSE(first->taken_from);
  clock.advance(29.999);
  EXPECT_FALSE(claim(new_lease({})));  // its lease holds for another millisecond
  clock.advance(0.001);
  const Lease next = new_lease({});
  const std::optional<ClaimedJob> second = claim(next);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->id, id);
  EXPECT_EQ(second->run, first->run);
  EXPECT_EQ(second->attempts, 2);
  EXPECT_EQ(second->taken_from, gone.owner);
  // The first worker's word on the job is stale: its outcome is dropped.
  EXPECT_FALSE(queue->end(*first, JobState::finished));
  EXPECT_EQ(queue->find(id).state, JobState::running);
  EXPECT_TRUE(queue->end(*second, JobState::finished));
  EXPECT_EQ(queue->find(id).state, JobState::finished);
}

TEST_F(Queue, AJobListsItsWorkersHeartbeatAndLeaseByTheClock) {
  const std::int64_t id = submit("job");
  const Lease lease = new_lease({});
  const std::optional<ClaimedJob> claimed = claim(lease);
  ASSERT_TRUE(claimed);
  clock.advance(7);
  JobInfo job = queue->find(id);
  EXPECT_EQ(job.worker, lease.owner);
  EXPECT_DOUBLE_EQ(*job.heartbeat_age, 7);
  EXPECT_DOUBLE_EQ(*job.lease_left, 23);
  RunStore runs(*db, clock);
  ASSERT_TRUE(runs.renew(claimed->run, lease).held);
  job = queue->find(id);
  EXPECT_DOUBLE_EQ(*job.heartbeat_age, 0);
  EXPECT_DOUBLE_EQ(*job.lease_left, 30);
}

TEST_F(Queue, SubmittedStartedAndEndedTimesAreTheClocks) {
  const std::int64_t id = submit("job");
  clock.advance(60);
  const std::optional<ClaimedJob> claimed = claim(new_lease({}));
  ASSERT_TRUE(claimed);
  clock.advance(0.125);
  ASSERT_TRUE(queue->end(*claimed, JobState::queued));  // handed back
  clock.advance(60);
  const std::optional<ClaimedJob> again = claim(new_lease({}));
  ASSERT_TRUE(again);
  clock.advance(60);
  ASSERT_TRUE(queue->end(*again, JobState::finished));
  const JobInfo job = queue->find(id);
  EXPECT_EQ(job.submitted_at, "2024-01-01T00:00:00.000Z");
  EXPECT_EQ(job.started_at, "2024-01-01T00:01:00.000Z");  // the first claim's
  EXPECT_EQ(job.ended_at, "2024-01-01T00:03:00.125Z");
}

TEST_F(Queue, ARunningJobIsCancelledAtOnceOnlyOnceItsWorkerIsGone) {
  const std::int64_t gone = submit("gone"), live = submit("live");
  ASSERT_EQ(claim(new_lease({}))->id, gone);
  clock.advance(20);
  const Lease live_lease = new_lease({});
  const std::optional<ClaimedJob> held = claim(live_lease);
  ASSERT_EQ(held->id, live);
  clock.advance(10);  // the first lease expires; the second holds for 20 s more
  EXPECT_TRUE(queue->cancel(gone));
  EXPECT_FALSE(queue->cancel(live));
  const JobInfo cancelled = queue->find(gone);
  EXPECT_EQ(cancelled.state, JobState::cancelled);
  EXPECT_EQ(cancelled.reason, "cancelled after its worker was gone");
  RunStore runs(*db, clock);
  EXPECT_EQ(runs.find_run(std::to_string(*cancelled.run)).status, RunStatus::interrupted);
  const JobInfo asked = queue->find(live);
  EXPECT_EQ(asked.state, JobState::running);
  EXPECT_TRUE(asked.cancel_requested);
  // Its worker's next heartbeat hears of it.
  EXPECT_TRUE(runs.renew(held->run, live_lease).cancel_requested);
}

}  // namespace
}  // namespace deburr
