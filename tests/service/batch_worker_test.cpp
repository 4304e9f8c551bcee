// Batch workers and the lease keeper in-process, on a clock the test moves
// on: the heartbeat's renewals, a lease lost while paused, a cancel heard at
// a heartbeat, an idle worker's look at its queue, and a worker paused past
// its lease whose job another worker finishes as if uninterrupted.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "service/batch_queue.hpp"
#include "service/batch_worker.hpp"
#include "service/lease_keeper.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"
#include "support/test_clock.hpp"

namespace deburr {
namespace {

Job small_job(int generations) {
  Job job;
  job.name = "worked";
  job.seed = 7;
  job.es.population = 12;
  job.stop.max_generations = generations;
  job.threads = 1;
  return job;
}

// Moves the clock on past the lease timeout once generation `at` is seen:
// the worker was paused that long.
struct PauseAt : GenerationObserver {
  test::TestClock& clock;
  int at;
  PauseAt(test::TestClock& c, int generation) : clock(c), at(generation) {}
  void on_generation(const GenerationRecord& record) override {
    if (record.generation == at) clock.advance(LeaseTerms{}.timeout_seconds + 1);
  }
};

class Worker : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    path = dir + "/queue.db";
    Database db(path, Database::Access::write);  // a worker needs the file
    hooks.clock = &clock;
    options.threads = 1;
    options.commit_interval = 0;
  }

  std::int64_t submit(const Job& job) {
    const JobRequest request{job, "", 0};
    return submit_jobs(path, {&request, 1}, clock).front();
  }

  // The seconds from the clock's start to the run's last heartbeat.
  std::string heartbeat() const {
    return test::sql_value(path, "SELECT printf('%.3f', heartbeat_at - 1704067200) FROM runs");
  }

  test::TestClock clock;
  std::string path;
  WorkerOptions options;
  WorkerHooks hooks;
  const EvaluatorFactory factory;
};

TEST_F(Worker, TheHeartbeatRenewsAtOnceThenEveryPeriodAndLosesALeasePausedPastItsTimeout) {
  const std::int64_t job = submit(small_job(1));
  Database db(path, Database::Access::update);
  JobQueue queue(db, clock);
  const Lease lease = new_lease({5, 30});
  const std::optional<ClaimedJob> claimed = queue.claim_next(
      lease, std::nullopt, [](const std::string& name, const std::string&, const std::string&) {
        return NewRun{name, "es", "line", 1, "", "{}", {"case1"}, "t", 1};
      });
  ASSERT_TRUE(claimed);
  clock.advance(3);
  // Each beat is done once the keeper's next wait has begun: the first at
  // once, the others when the clock reaches them.
  int waits = clock.waits_begun();
  auto beat_after = [&](double seconds) {
    clock.advance(seconds);
    return clock.await_waits_begun(++waits);
  };
  LeaseKeeper keeper(path, claimed->run, lease, clock);
  waits += 2;  // the first wait, already due, then the wait for the next beat
  ASSERT_TRUE(clock.await_waits_begun(waits));
  EXPECT_EQ(heartbeat(), "3.000");
  ASSERT_TRUE(beat_after(5));
  EXPECT_EQ(heartbeat(), "8.000");
  // A cancel is heard at the next renewal.
  EXPECT_FALSE(cancel_job(path, job, clock));
  EXPECT_FALSE(keeper.cancel_requested());
  ASSERT_TRUE(beat_after(5));
  EXPECT_TRUE(keeper.cancel_requested());
  EXPECT_FALSE(keeper.lost());
  // Paused past the timeout: the lease is not renewed, and the keeper says so.
  ASSERT_TRUE(beat_after(31));
  EXPECT_TRUE(keeper.lost());
  EXPECT_EQ(heartbeat(), "13.000");
}

TEST_F(Worker, AnIdleWorkerLooksAtItsQueueAgainAfterItsPollPeriod) {
  options.max_jobs = 1;
  options.poll_seconds = 60;
  std::atomic<bool> drain{false};
  hooks.drain = &drain;
  WorkerSummary summary;
  std::thread worker([&] { summary = run_worker(path, options, factory, hooks); });
  const bool waiting = clock.await_waits_begun(1);  // it found the queue empty
  const std::int64_t job = submit(small_job(2));
  // It waits for its clock, which stands still: the job is not looked at.
  EXPECT_EQ(find_job(path, job, clock).state, JobState::queued);
  if (waiting) clock.advance(60);
  drain.store(!waiting);  // a worker that never waits is stopped rather than left running
  worker.join();
  ASSERT_TRUE(waiting);
  EXPECT_EQ(summary.jobs, 1);
  const JobInfo done = find_job(path, job, clock);
  EXPECT_EQ(done.state, JobState::finished);
  EXPECT_EQ(done.started_at, "2024-01-01T00:01:00.000Z");
}

// Fencing: the paused worker stops with LeaseLost, writing nothing after the
// loss; the next worker takes the job over and ends it as a plain train.
TEST_F(Worker, AJobOfAWorkerPausedPastItsLeaseIsTakenOverAndEndsAsIfUninterrupted) {
  const Job job = small_job(6);
  const std::int64_t id = submit(job);
  options.once = true;
  PauseAt pause(clock, 2);
  WorkerHooks paused = hooks;
  paused.observers = {&pause};
  EXPECT_THROW(run_worker(path, options, factory, paused), LeaseLost);
  EXPECT_EQ(find_job(path, id, clock).state, JobState::running);
  EXPECT_LT(std::stoi(test::sql_value(path, "SELECT count(*) FROM generations")), 7);

  const WorkerSummary summary = run_worker(path, options, factory, hooks);
  EXPECT_EQ(summary.jobs, 1);
  const JobInfo taken = find_job(path, id, clock);
  EXPECT_EQ(taken.state, JobState::finished);
  EXPECT_EQ(taken.attempts, 2);
  const std::string plain = dir + "/plain.db";
  train(plain, NewTraining{job, "", {}}, factory);
  EXPECT_EQ(test::run_content(path, 1), test::run_content(plain, 1));
}

TEST_F(Worker, MaxJobsStopsAWorkerAndAJobThatCannotRunFailsWithItsReason) {
  std::vector<JobRequest> requests;
  for (std::uint64_t seed : {1, 2, 3}) {
    Job job = small_job(1);
    job.seed = seed;
    requests.push_back({job, "", 0});
  }
  submit_jobs(path, requests, clock);
  // A job whose stored form no longer reads as a job.
  test::sql_exec(path,
                 "UPDATE jobs SET job_resolved = '{\"es\": {\"population\": 0}}' "
                 "WHERE id = 1");
  options.max_jobs = 1;  // the job that fails is not one of them: it is never trained
  EXPECT_EQ(run_worker(path, options, factory, hooks).jobs, 1);
  const std::vector<JobInfo> jobs = list_jobs(path, clock);
  EXPECT_EQ(jobs[0].state, JobState::failed);
  EXPECT_NE(jobs[0].reason.find("es.population"), std::string::npos) << jobs[0].reason;
  EXPECT_EQ(jobs[1].state, JobState::finished);
  EXPECT_EQ(jobs[2].state, JobState::queued);
}

}  // namespace
}  // namespace deburr
