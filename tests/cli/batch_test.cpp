// The batch queue from outside: deburr submit, worker, jobs and cancel, with
// workers killed, paused, drained and cancelled. Every finished job must
// equal a plain `deburr train` of the same job.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/run_command.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"

namespace deburr {
namespace {

using test::run_deburr;

// Renewed every 0.1 s, so that a cancel is heard soon; a lease of a worker
// killed or paused is ended by test::expire_leases(), not waited out, and a
// live worker slowed down by a busy machine keeps its lease.
const std::vector<std::string> kLease = {"--heartbeat", "0.1", "--lease-timeout", "30"};

class Batch : public test::TempDirTest {
 protected:
  std::string db() const { return dir + "/queue.db"; }

  // A job file of `generations` generations of 30 (about 25 ms each).
  std::string job_file(int generations, const std::string& name = "job.toml") const {
    const std::string path = dir + "/" + name;
    test::write_file(path, "seed = 1\n[es]\npopulation = 30\n[stop]\nmax_generations = " +
                               std::to_string(generations) + "\n");
    return path;
  }

  test::Background start_worker(std::vector<std::string> extra) const {
    std::vector<std::string> args = {"worker", "--db", db(), "--threads", "1", "--poll", "0.05"};
    args.insert(args.end(), kLease.begin(), kLease.end());
    args.insert(args.end(), extra.begin(), extra.end());
    return test::start_deburr(args);
  }

  nlohmann::json jobs() const {
    const test::CommandResult r = run_deburr({"jobs", "--db", db(), "--json"});
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out);
  }

  // The stored content of a plain `train` of `job_file` with `seed`.
  std::vector<std::string> plain_run(const std::string& job, std::uint64_t seed) const {
    const std::string path = dir + "/plain-" + std::to_string(seed) + ".db";
    const test::CommandResult r = run_deburr(
        {"train", "--config", job, "--seed", std::to_string(seed), "--db", path, "--quiet"});
    EXPECT_EQ(r.status, 0) << r.err;
    return test::run_content(path, 1);
  }

  // Stops the worker `pid` (SIGSTOP) at a moment it holds no write
  // transaction: one stopped inside a commit keeps SQLite's write lock, and
  // every other writer of the file waits for it (SQLite's locking; no lease
  // can take a lock back).
  void pause_outside_a_write(pid_t pid) const {
    for (int attempt = 0; attempt < 1000; ++attempt) {
      kill(pid, SIGSTOP);
      for (int wait = 0; wait < 1000 && process_state(pid) != 'T'; ++wait) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      if (process_state(pid) == 'T' && test::write_lock_free(db())) return;
      kill(pid, SIGCONT);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    FAIL() << "the worker never stopped outside a write transaction";
  }

  // The state letter of /proc/PID/stat (R, S, T for stopped, ...).
  static char process_state(pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(stat, line);
    const std::size_t end = line.rfind(')');  // the command name may hold spaces
    return end != std::string::npos && end + 2 < line.size() ? line[end + 2] : '?';
  }

  void wait_for(const std::string& query, int at_least) const {
    if (!test::wait_for_count(db(), query, at_least)) FAIL() << "timed out waiting for " << query;
  }
};

TEST_F(Batch, ThreeWorkersRunTwelveJobsEachOnceAsPlainTrainingsWould) {
  const std::string job = job_file(12);
  const test::CommandResult submitted =
      run_deburr({"submit", job, "--seeds", "1-12", "--db", db()});
  ASSERT_EQ(submitted.status, 0) << submitted.err;
  EXPECT_EQ(test::count_lines(submitted.out), 12) << submitted.out;
  EXPECT_NE(submitted.out.find("queued job 12 (default [seed=12])"), std::string::npos)
      << submitted.out;
  std::vector<test::Background> workers;
  for (int w = 0; w < 3; ++w) workers.push_back(start_worker({"--once"}));
  for (test::Background& worker : workers) {
    const test::CommandResult r = test::wait_deburr(worker);
    EXPECT_EQ(r.status, 0) << r.err;
  }
  const nlohmann::json listed = jobs();
  ASSERT_EQ(listed.size(), 12u);
  EXPECT_EQ(test::sql_value(db(), "SELECT count(*) FROM runs"), "12");
  for (const nlohmann::json& j : listed) {
    EXPECT_EQ(j["state"], "finished") << j.dump();
    EXPECT_EQ(j["attempts"], 1) << j.dump();
    EXPECT_EQ(j["generations"], 13) << j.dump();
    const int seed = j["id"].get<int>();
    EXPECT_EQ(test::run_content(db(), j["run"].get<int>()), plain_run(job, seed)) << j.dump();
  }
}

TEST_F(Batch, AJobOfAKilledWorkerIsTakenOverAndEndsAsIfUninterrupted) {
  const std::string job = job_file(100);
  ASSERT_EQ(run_deburr({"submit", job, "--db", db()}).status, 0);
  test::Background first = start_worker({});
  wait_for("SELECT count(*) FROM generations", 5);
  kill(first.pid, SIGKILL);
  test::wait_deburr(first);
  EXPECT_EQ(jobs()[0]["state"], "running");  // until its lease expires
  test::expire_leases(db());
  test::Background second = start_worker({"--max-jobs", "1"});
  const test::CommandResult r = test::wait_deburr(second);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("whose lease expired"), std::string::npos) << r.err;
  const nlohmann::json j = jobs()[0];
  EXPECT_EQ(j["state"], "finished");
  EXPECT_EQ(j["attempts"], 2);
  EXPECT_EQ(test::run_content(db(), 1), plain_run(job, 1));
}

// Fencing: a worker paused past its lease is taken over; once it runs again
// it writes nothing, says so in one line, and stops.
TEST_F(Batch, AWorkerPausedPastItsLeaseNeverWritesAgain) {
  const std::string job = job_file(150);
  ASSERT_EQ(run_deburr({"submit", job, "--db", db()}).status, 0);
  test::Background paused = start_worker({});
  wait_for("SELECT count(*) FROM generations", 5);
  pause_outside_a_write(paused.pid);
  test::expire_leases(db());  // paused past its lease
  test::Background second = start_worker({"--max-jobs", "1"});
  // The second worker holds the job and trains on.
  wait_for("SELECT count(*) FROM jobs WHERE attempts = 2", 1);
  const std::string stored = test::sql_value(db(), "SELECT count(*) FROM generations");
  wait_for("SELECT count(*) FROM generations", std::stoi(stored) + 5);
  kill(paused.pid, SIGCONT);
  const test::CommandResult woke = test::wait_deburr(paused);
  EXPECT_EQ(woke.status, 2) << woke.err;
  ASSERT_NE(woke.err.find("deburr: error:"), std::string::npos) << woke.err;
  EXPECT_EQ(test::count_lines(woke.err.substr(woke.err.find("deburr: error:"))), 1) << woke.err;
  EXPECT_NE(woke.err.find("lost its lease"), std::string::npos) << woke.err;
  const test::CommandResult r = test::wait_deburr(second);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(jobs()[0]["state"], "finished");
  EXPECT_EQ(test::run_content(db(), 1), plain_run(job, 1));
}

TEST_F(Batch, ADrainedWorkerStoresTheGenerationInFlightAndHandsTheJobBack) {
  const std::string job = job_file(100);
  ASSERT_EQ(run_deburr({"submit", job, "--db", db()}).status, 0);
  test::Background worker = start_worker({});
  wait_for("SELECT count(*) FROM generations", 5);
  kill(worker.pid, SIGTERM);
  const test::CommandResult drained = test::wait_deburr(worker);
  EXPECT_EQ(drained.status, 0) << drained.err;
  EXPECT_NE(drained.err.find("handed back to the queue"), std::string::npos) << drained.err;
  nlohmann::json j = jobs()[0];
  EXPECT_EQ(j["state"], "queued");
  EXPECT_EQ(test::sql_value(db(), "SELECT status || ' ' || stop_reason FROM runs"),
            "interrupted interrupted");
  // Nothing cut short: the generations stored are 0 .. n - 1.
  EXPECT_EQ(test::sql_value(db(), "SELECT max(gen) + 1 - count(*) FROM generations"), "0");
  test::Background next = start_worker({"--once"});
  EXPECT_EQ(test::wait_deburr(next).status, 0);
  j = jobs()[0];
  EXPECT_EQ(j["state"], "finished");
  EXPECT_EQ(j["attempts"], 2);
  EXPECT_EQ(test::run_content(db(), 1), plain_run(job, 1));
}

TEST_F(Batch, CancelStopsAQueuedJobAtOnceAndARunningOneAtAGenerationBoundary) {
  const std::string job = job_file(400);
  ASSERT_EQ(run_deburr({"submit", job, "--db", db()}).status, 0);
  ASSERT_EQ(run_deburr({"submit", job, "--db", db()}).status, 0);
  test::Background worker = start_worker({"--once"});
  wait_for("SELECT count(*) FROM generations", 3);
  const test::CommandResult queued = run_deburr({"cancel", "2", "--db", db()});
  EXPECT_EQ(queued.status, 0) << queued.err;
  EXPECT_EQ(queued.out, "job 2 cancelled\n");
  const test::CommandResult running = run_deburr({"cancel", "1", "--db", db()});
  EXPECT_EQ(running.status, 0) << running.err;
  EXPECT_NE(running.out.find("next generation boundary"), std::string::npos) << running.out;
  EXPECT_EQ(test::wait_deburr(worker).status, 0);
  const nlohmann::json listed = jobs();
  EXPECT_EQ(listed[0]["state"], "cancelled");
  EXPECT_EQ(listed[1]["state"], "cancelled");
  EXPECT_TRUE(listed[1]["run"].is_null());  // never started
  EXPECT_EQ(test::sql_value(db(), "SELECT count(*) FROM runs"), "1");
  EXPECT_EQ(test::sql_value(db(), "SELECT status || ' ' || stop_reason FROM runs"),
            "interrupted cancelled");
  const int kept = std::stoi(test::sql_value(db(), "SELECT count(*) FROM generations"));
  EXPECT_GE(kept, 3);
  EXPECT_LT(kept, 200);  // stopped soon after the cancel, long before its 401 generations
  EXPECT_EQ(test::sql_value(db(), "SELECT max(gen) + 1 - count(*) FROM generations"), "0");
  // An ended job cannot be cancelled, nor an unknown one.
  for (const char* id : {"1", "9"}) {
    const test::CommandResult refused = run_deburr({"cancel", id, "--db", db()});
    EXPECT_EQ(refused.status, 2);
    EXPECT_EQ(test::count_lines(refused.err), 1) << refused.err;
  }
  EXPECT_NE(run_deburr({"cancel", "1", "--db", db()}).err.find("job 1 is cancelled"),
            std::string::npos);
  EXPECT_NE(run_deburr({"cancel", "9", "--db", db()}).err.find("no job 9"), std::string::npos);
}

// A cancel that meets a drain: the job ends cancelled, not queued, and its
// run, resumed by hand, trains to the end undisturbed by the old cancel.
TEST_F(Batch, ACancelBeforeADrainEndsTheJobCancelledAndLeavesItsRunResumable) {
  const std::string job = job_file(150);
  ASSERT_EQ(run_deburr({"submit", job, "--db", db()}).status, 0);
  test::Background worker = start_worker({});
  wait_for("SELECT count(*) FROM generations", 3);
  ASSERT_EQ(run_deburr({"cancel", "1", "--db", db()}).status, 0);
  kill(worker.pid, SIGTERM);
  EXPECT_EQ(test::wait_deburr(worker).status, 0);
  EXPECT_EQ(jobs()[0]["state"], "cancelled");
  test::Background next = start_worker({"--once"});
  EXPECT_EQ(test::wait_deburr(next).status, 0);
  EXPECT_EQ(test::sql_value(db(), "SELECT attempts FROM jobs"), "1");
  const test::CommandResult resumed = run_deburr({"resume", "1", "--db", db(), "--quiet"});
  EXPECT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(test::sql_value(db(), "SELECT status FROM runs"), "finished");
  EXPECT_EQ(test::run_content(db(), 1), plain_run(job, 1));
}

// A handed-back job whose run `deburr resume` holds is left to it, not failed.
TEST_F(Batch, AQueuedJobWhoseRunIsHeldElsewhereIsSkipped) {
  const std::string job = job_file(150);
  ASSERT_EQ(run_deburr({"submit", job, "--db", db()}).status, 0);
  test::Background worker = start_worker({});
  wait_for("SELECT count(*) FROM generations", 3);
  kill(worker.pid, SIGTERM);
  EXPECT_EQ(test::wait_deburr(worker).status, 0);
  test::Background resume = test::start_deburr({"resume", "1", "--db", db(), "--quiet"});
  wait_for("SELECT count(*) FROM runs WHERE status = 'running'", 1);
  test::Background skipping = start_worker({"--once"});
  EXPECT_EQ(test::wait_deburr(skipping).status, 0);
  EXPECT_EQ(jobs()[0]["state"], "queued");
  EXPECT_EQ(test::wait_deburr(resume).status, 0);
  // Its run finished meanwhile: the next worker marks the job so.
  test::Background last = start_worker({"--once"});
  EXPECT_EQ(test::wait_deburr(last).status, 0);
  EXPECT_EQ(jobs()[0]["state"], "finished");
  EXPECT_EQ(test::run_content(db(), 1), plain_run(job, 1));
}

TEST_F(Batch, ASweepFileQueuesEveryCombination) {
  const std::string sweep = dir + "/sweep.toml";
  test::write_file(sweep,
                   "[stop]\nmax_generations = 1\n[sweep]\noptimizer = [\"es\", \"cmaes\"]\n"
                   "\"settings.kb\" = [1e-4, 2e-4]\n");
  const test::CommandResult r = run_deburr({"submit", sweep, "--seeds", "1,2", "--db", db()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::count_lines(r.out), 8);
  EXPECT_NE(r.out.find("(default [optimizer=cmaes settings.kb=2e-04 seed=2])"), std::string::npos)
      << r.out;
  const nlohmann::json listed = jobs();
  ASSERT_EQ(listed.size(), 8u);
  EXPECT_EQ(listed[0]["state"], "queued");
}

TEST_F(Batch, BadSubmissionsQueueNothing) {
  const std::string bad = dir + "/bad.toml";
  test::write_file(bad, "[sweep]\nseed = []\n");
  const std::string good = job_file(1);
  const std::vector<std::vector<std::string>> cases = {
      {"submit", bad, "--db", db()},
      {"submit", good, "--seeds", "5-2", "--db", db()},
      {"submit", good, "--seeds", "x", "--db", db()},
      {"submit", good, "--set", "kb=-1", "--db", db()},
      {"submit", dir + "/missing.toml", "--db", db()},
  };
  for (const std::vector<std::string>& args : cases) {
    const test::CommandResult r = run_deburr(args);
    EXPECT_EQ(r.status, 2) << args[1];
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(db()));
}

// A [sweep] over seed beside --seeds, a seed named twice and jobs that
// differ only where the job does not look were queued as separate jobs of
// one result.
TEST_F(Batch, SubmissionsOfJobsThatWouldTrainAlikeQueueNothing) {
  const std::string job = job_file(1);
  const std::string seeds = dir + "/seeds.toml";
  test::write_file(seeds, "[sweep]\nseed = [1, 2]\n");
  const std::string cmaes = dir + "/cmaes.toml";
  test::write_file(cmaes, "optimizer = \"cmaes\"\n[sweep]\n\"es.population\" = [10, 30]\n");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"submit", seeds, "--seeds", "5", "--db", db()}, "lists seed and --seeds sets it too"},
      {{"submit", job, "--seeds", "1-3,2,2", "--db", db()}, "names seed 2 more than once"},
      {{"submit", cmaes, "--db", db()},
       "jobs 'default [es.population=10]' and 'default [es.population=30]' would train alike"},
  };
  for (const auto& [args, mention] : cases) {
    const test::CommandResult r = run_deburr(args);
    EXPECT_EQ(r.status, 2) << args[1] << ": " << r.out;
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(mention), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(db()));
}

TEST_F(Batch, SubmitTakesTheOptimizerFromTheCommandLine) {
  ASSERT_EQ(run_deburr({"submit", job_file(1), "--optimizer", "cmaes", "--db", db()}).status, 0);
  EXPECT_EQ(test::sql_value(db(), "SELECT json_extract(job_resolved, '$.optimizer') FROM jobs"),
            "cmaes");
}

// The largest 64-bit number as a seed once wrapped the seed loop around and
// ended in an allocation failure (exit 1); seeds stop at 2^53 - 1, as for
// `train --seed`.
TEST_F(Batch, SeedsPastTwoToThe53rdAreRefusedInOneLine) {
  const std::string job = job_file(1);
  for (const std::string seeds :
       {"18446744073709551615", "9007199254740991-18446744073709551615"}) {
    const test::CommandResult r = run_deburr({"submit", job, "--seeds", seeds, "--db", db()});
    EXPECT_EQ(r.status, 2) << seeds << ": " << r.err;
    EXPECT_EQ(r.err, "deburr: error: --seeds '" + seeds + "': seed 18446744073709551615 is out " +
                         "of range: use 0 to 9007199254740991\n");
  }
  EXPECT_FALSE(std::filesystem::exists(db()));
  const test::CommandResult largest =
      run_deburr({"submit", job, "--seeds", "9007199254740991", "--db", db()});
  EXPECT_EQ(largest.status, 0) << largest.err;
  EXPECT_EQ(largest.out, "queued job 1 (default [seed=9007199254740991]) in " + db() + "\n");
}

}  // namespace
}  // namespace deburr
