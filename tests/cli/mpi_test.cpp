// deburr under mpirun on this host, as a cluster user runs it: results
// bit-identical to the thread backend for any ranks and threads, a killed
// rank, SIGINT to mpirun, resuming across backends, and ranks refused at
// start-up.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/run_command.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"

namespace deburr {
namespace {

int count_of(const std::string& text, const std::string& part) {
  int n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) {
    ++n;
  }
  return n;
}

// The children of process `parent` whose MPI rank is `rank`.
int rank_pid(int parent, int rank) {
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const std::size_t close = text.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(text.substr(close + 2));
    std::string state;
    int ppid = 0;
    fields >> state >> ppid;
    if (ppid != parent) continue;
    std::ifstream environ(entry.path() / "environ");
    std::string env((std::istreambuf_iterator<char>(environ)), std::istreambuf_iterator<char>());
    if (env.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') !=
        std::string::npos) {
      return std::stoi(name);
    }
  }
  return -1;
}

class MpiTest : public test::TempDirTest {
 protected:
  std::string path(const std::string& name) { return dir + "/" + name; }

  // A job file: two cases, so that chunks split individuals across ranks.
  std::string job_file(const std::string& optimizer, int population, int generations) {
    const std::string file = path(optimizer + ".toml");
    test::write_file(file, "optimizer = \"" + optimizer +
                               "\"\nseed = 11\ncases = [\"case1\", \"case2\"]\n[" + optimizer +
                               "]\npopulation = " + std::to_string(population) +
                               "\n[stop]\nmax_generations = " + std::to_string(generations) + "\n");
    return file;
  }

  // The run as the thread backend stores it, uninterrupted.
  std::vector<std::string> reference(const std::string& job) {
    const std::string db = path("reference.db");
    const test::CommandResult r = test::run_deburr(
        {"train", "--config", job, "--db", db, "--threads", "2", "--backend", "threads", "-q"});
    EXPECT_EQ(r.status, 0) << r.err;
    return test::run_content(db, 1);
  }

  // A long job, for interrupting it.
  std::string long_job() { return job_file("es", 40, 60); }

  // `job` training on 2 ranks into `db`, once it has stored 2 generations.
  test::Background start_long_run(const std::string& job, const std::string& db) {
    test::Background mpirun = test::start_mpirun(
        test::mpirun_args(2, {"train", "--config", job, "--db", db, "--threads", "1", "-q"}));
    EXPECT_TRUE(test::wait_for_count(db, "SELECT count(*) FROM generations", 2));
    return mpirun;
  }
};

struct Layout {
  std::string optimizer;
  int ranks;
  int threads;
  int population = 0;  // 0: 10 for the ES, 14 for CMA-ES
};

void PrintTo(const Layout& layout, std::ostream* out) {
  *out << layout.optimizer << " on " << layout.ranks << " rank(s) x " << layout.threads
       << " thread(s)";
  if (layout.population > 0) *out << ", population " << layout.population;
}

class MpiLayouts : public MpiTest, public ::testing::WithParamInterface<Layout> {};

TEST_P(MpiLayouts, StoreWhatTheThreadBackendStores) {
  const Layout layout = GetParam();
  const int population = layout.population > 0      ? layout.population
                         : layout.optimizer == "es" ? 10
                                                    : 14;
  const std::string job = job_file(layout.optimizer, population, 3);
  const std::string db = path("mpi.db");
  const test::CommandResult r = test::run_mpirun(
      layout.ranks,
      {"train", "--config", job, "--db", db, "--threads", std::to_string(layout.threads), "-q"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(count_of(r.out, "run 1 "), 2) << "only rank 0 prints: " << r.out;  // start, summary
  const std::string where = layout.ranks > 1 ? std::to_string(layout.ranks) + " ranks x " +
                                                   std::to_string(layout.threads) + " thread(s)"
                                             : std::to_string(layout.threads) + " thread(s)";
  EXPECT_NE(r.out.find("on " + where + ";"), std::string::npos) << r.out;
  EXPECT_EQ(test::run_content(db, 1), reference(job));
}

INSTANTIATE_TEST_SUITE_P(
    Mpi, MpiLayouts,
    ::testing::Values(Layout{"es", 1, 1}, Layout{"es", 1, 2}, Layout{"es", 2, 1},
                      Layout{"es", 2, 2}, Layout{"es", 3, 1}, Layout{"es", 3, 2},
                      Layout{"cmaes", 1, 1}, Layout{"cmaes", 1, 2}, Layout{"cmaes", 2, 1},
                      Layout{"cmaes", 2, 2}, Layout{"cmaes", 3, 1}, Layout{"cmaes", 3, 2},
                      // Each worker holds several chunks at once,
                      // its lanes running on from one to the next.
                      Layout{"es", 3, 2, 100}),
    [](const ::testing::TestParamInfo<Layout>& param) {
      const Layout& layout = param.param;
      return layout.optimizer + "_" + std::to_string(layout.ranks) + "ranks_" +
             std::to_string(layout.threads) + "threads" +
             (layout.population > 0 ? "_population" + std::to_string(layout.population) : "");
    });

// A cvar job (three cases, the worst two averaged) on 3 ranks stores its
// fitness and its bests' case scores as the thread backend does.
TEST_F(MpiTest, ACvarJobStoresWhatTheThreadBackendStores) {
  const std::string job = path("cvar.toml");
  test::write_file(job,
                   "seed = 5\ncases = [\"case1\", \"case2\", \"case3\"]\nfitness = \"cvar\"\n"
                   "cvar_alpha = 0.5\n[es]\npopulation = 10\n[stop]\nmax_generations = 2\n");
  const std::string db = path("mpi.db");
  const test::CommandResult r =
      test::run_mpirun(3, {"train", "--config", job, "--db", db, "--threads", "1", "-q"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::sql_value(db, "SELECT count(*) FROM generations WHERE best = best_cvar_score"),
            "3");
  EXPECT_EQ(test::run_content(db, 1), reference(job));
}

// A job with validation and test sets on 3 ranks stores its validation
// rows, each generation's validation best and the test scores as the thread
// backend does: the workers build each set's problem in turn.
TEST_F(MpiTest, AValidatedJobStoresWhatTheThreadBackendStores) {
  const std::string job = path("validated.toml");
  test::write_file(job,
                   "seed = 5\ncases = [\"case1\"]\nvalidation = [\"case2\"]\ntest = [\"case3\"]\n"
                   "[es]\npopulation = 10\n[stop]\nmax_generations = 3\n");
  const std::string db = path("mpi.db");
  const test::CommandResult r =
      test::run_mpirun(3, {"train", "--config", job, "--db", db, "--threads", "1", "-q"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::sql_value(db,
                            "SELECT count(*) FROM held_out_results WHERE held_out_set = "
                            "'validation'"),
            "12");
  EXPECT_EQ(test::sql_value(db,
                            "SELECT count(*) FROM held_out_results WHERE held_out_set = "
                            "'test'"),
            "1");
  EXPECT_EQ(test::run_content(db, 1), reference(job));
}

// A job that resamples its drawn set every 2 generations, with an elite and
// a validation set, on 3 ranks stores what the thread backend stores: the
// workers build each epoch's set, and the validation set's, in turn.
TEST_F(MpiTest, AResampledValidatedJobStoresWhatTheThreadBackendStores) {
  const std::string job = path("resampled.toml");
  test::write_file(job,
                   "seed = 5\ncases = [\"case1\", { generate = 2, seed = 11 }]\nresample = 2\n"
                   "validation = [\"case2\"]\nvalidation_top_k = 2\n[es]\npopulation = 6\n"
                   "elite = 1\n[stop]\nmax_generations = 3\n");
  const std::string db = path("mpi.db");
  const test::CommandResult r =
      test::run_mpirun(3, {"train", "--config", job, "--db", db, "--threads", "1", "-q"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::sql_value(db, "SELECT evaluated FROM generations WHERE gen = 2"), "6");
  EXPECT_EQ(test::run_content(db, 1), reference(job));
}

using MpiFaults = MpiTest;

TEST_F(MpiFaults, AKilledRankEndsTheJobInOneLineAndTheRunResumesIdentical) {
  const std::string job = long_job(), db = path("killed.db");
  test::Background mpirun = start_long_run(job, db);
  const int worker = rank_pid(mpirun.pid, 1);
  ASSERT_GT(worker, 0);
  kill(worker, SIGKILL);
  const test::CommandResult r = test::wait_deburr(mpirun);
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(count_of(r.err, "deburr: "), 1) << r.err;
  EXPECT_NE(r.err.find("deburr: error: rank 1 (process " + std::to_string(worker)),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("died while the ranks were evaluating; run 1 keeps its stored "
                       "generations: deburr resume 1 --db " +
                       db + "\n"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(test::sql_value(db, "SELECT status FROM runs"), "failed");
  EXPECT_EQ(test::sql_value(db, "PRAGMA integrity_check"), "ok");

  // Resumed without MPI, it ends as if nothing had happened.
  const test::CommandResult resumed = test::run_deburr({"resume", "1", "--db", db, "-q"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(test::run_content(db, 1), reference(job));
}

TEST_F(MpiFaults, AWorkerStoppedAloneEndsTheJobInOneLineAndTheRunResumesIdentical) {
  const std::string job = long_job(), db = path("stopped.db");
  test::Background mpirun = start_long_run(job, db);
  const int worker = rank_pid(mpirun.pid, 1);
  ASSERT_GT(worker, 0);
  kill(worker, SIGTERM);  // rank 0 gets no signal: the generation cannot complete
  const test::CommandResult r = test::wait_deburr(mpirun);
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(count_of(r.err, "deburr: "), 1) << r.err;
  EXPECT_NE(r.err.find("rank 1 (process " + std::to_string(worker) + " on "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(") was stopped by a signal; run 1 keeps its stored generations"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(test::sql_value(db, "SELECT status FROM runs"), "failed");
  const test::CommandResult resumed = test::run_deburr({"resume", "1", "--db", db, "-q"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(test::run_content(db, 1), reference(job));
}

TEST_F(MpiFaults, ThreadsZeroIsEachRanksOwnShareOfTheCores) {
  // mpirun binds each of 2 ranks to one core: each takes one thread.
  test::Background mpirun = test::start_mpirun(
      {"--allow-run-as-root", "--bind-to", "core", "-np", "2", DEBURR_BINARY, "train", "--db",
       path("bound.db"), "--generations", "1", "--threads", "0", "-q"});
  const test::CommandResult r = test::wait_deburr(mpirun);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("on 2 ranks x 1 thread(s);"), std::string::npos) << r.out;
}

TEST_F(MpiFaults, SigintToMpirunStopsEveryRankAndTheRunResumesIdenticalOnOtherRanks) {
  const std::string job = long_job(), db = path("interrupted.db");
  test::Background mpirun = start_long_run(job, db);
  kill(mpirun.pid, SIGINT);
  const test::CommandResult r = test::wait_deburr(mpirun);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("deburr: interrupted; continue with: deburr resume 1 --db " + db),
            std::string::npos)
      << r.err;
  EXPECT_EQ(test::sql_value(db, "SELECT status FROM runs"), "interrupted");

  const test::CommandResult resumed =
      test::run_mpirun(3, {"resume", "1", "--db", db, "--threads", "1", "-q"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("on 3 ranks x 1 thread(s)"), std::string::npos) << resumed.out;
  EXPECT_EQ(test::run_content(db, 1), reference(job));
}

// Each session of the run is stored with the ranks and threads that
// evaluated it, and `show` says them (the rank count was once not kept).
TEST_F(MpiFaults, ARunStartedWithoutMpiResumesUnderMpiIdenticalAndShowsEachSessionsRanks) {
  const std::string job = long_job(), db = path("threads.db");
  test::Background process =
      test::start_deburr({"train", "--config", job, "--db", db, "--threads", "1", "-q"});
  ASSERT_TRUE(test::wait_for_count(db, "SELECT count(*) FROM generations", 2));
  kill(process.pid, SIGINT);
  ASSERT_EQ(test::wait_deburr(process).status, 130);
  const std::string stored = test::sql_value(db, "SELECT count(*) FROM generations");

  const test::CommandResult resumed =
      test::run_mpirun(2, {"resume", "1", "--db", db, "--threads", "2", "-q"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("on 2 ranks x 2 thread(s)"), std::string::npos) << resumed.out;
  EXPECT_EQ(test::run_content(db, 1), reference(job));

  const test::CommandResult shown = test::run_deburr({"show", "1", "--db", db});
  ASSERT_EQ(shown.status, 0) << shown.err;
  EXPECT_NE(shown.out.find("\n  evaluated on 1 rank x 1 thread(s) from generation 0; 2 ranks x "
                           "2 thread(s) from generation " +
                           stored + "\n"),
            std::string::npos)
      << shown.out;
  const test::CommandResult json = test::run_deburr({"show", "1", "--db", db, "--json"});
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json sessions = nlohmann::json::parse(json.out)["run"]["sessions"];
  ASSERT_EQ(sessions.size(), 2u) << sessions;
  EXPECT_EQ(sessions[0]["backend"], "threads");
  EXPECT_EQ(sessions[0]["ranks"], 1);
  EXPECT_EQ(sessions[1]["backend"], "mpi");
  EXPECT_EQ(sessions[1]["ranks"], 2);
  EXPECT_EQ(sessions[1]["threads"], 2);
  EXPECT_EQ(sessions[1]["first_gen"], std::stoi(stored));
}

// A batch worker under mpirun spreads each job over the ranks; every job
// stores what a plain training stores.
TEST_F(MpiFaults, AWorkerUnderMpirunTrainsJobsOnEveryRank) {
  const std::string job = job_file("es", 20, 8), db = path("queue.db");
  for (int copy = 0; copy < 2; ++copy) {
    ASSERT_EQ(test::run_deburr({"submit", job, "--db", db}).status, 0);
  }
  const test::CommandResult worked =
      test::run_mpirun(2, {"worker", "--db", db, "--once", "--threads", "1"});
  ASSERT_EQ(worked.status, 0) << worked.err;
  EXPECT_NE(worked.err.find("on 2 ranks x 1 thread(s)"), std::string::npos) << worked.err;
  EXPECT_EQ(test::sql_value(db, "SELECT count(*) FROM jobs WHERE state = 'finished'"), "2");
  const std::vector<std::string> plain = reference(job);
  EXPECT_EQ(test::run_content(db, 1), plain);
  EXPECT_EQ(test::run_content(db, 2), plain);
}

// mpirun with rank 0 as given and rank 1 started by `second` (its program and
// arguments, after mpirun's own for it).
test::CommandResult two_programs(const std::vector<std::string>& first,
                                 const std::vector<std::string>& second) {
  std::vector<std::string> args = test::mpirun_args(1, first);
  args.insert(args.end(), {":", "-np", "1"});
  args.insert(args.end(), second.begin(), second.end());
  test::Background mpirun = test::start_mpirun(args);
  return test::wait_deburr(mpirun);
}

// The one line rank 0 refuses with, and nothing stored.
void expect_refused(const test::CommandResult& r, const std::string& db, const std::string& why) {
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(count_of(r.err, "deburr: "), 1) << r.err;
  EXPECT_NE(r.err.find("deburr: error: rank 1 (on "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(db));
}

TEST_F(MpiFaults, ARankRunningAnotherBinaryIsRefusedAtStartUp) {
  const std::string other = path("deburr-other"), db = path("refused.db");
  std::filesystem::copy_file(DEBURR_BINARY, other);
  std::ofstream(other, std::ios::app) << "x";  // another build, as far as its bytes go
  const std::vector<std::string> train = {"train", "--db", db, "-q"};
  std::vector<std::string> second = {other};
  second.insert(second.end(), train.begin(), train.end());
  expect_refused(two_programs(train, second), db,
                 "runs another deburr binary than rank 0 (deburr ");
}

TEST_F(MpiFaults, ARankLoadingAnotherLibmIsRefusedAtStartUp) {
  Dl_info info{};
  ASSERT_NE(dladdr(dlsym(RTLD_DEFAULT, "exp"), &info), 0);
  const std::string libm_dir = path("libm"), db = path("refused.db");
  std::filesystem::create_directory(libm_dir);
  const std::filesystem::path libm =
      std::filesystem::path(libm_dir) / std::filesystem::path(info.dli_fname).filename();
  std::filesystem::copy_file(info.dli_fname, libm);
  std::ofstream(libm, std::ios::app) << "x";
  const std::vector<std::string> train = {"train", "--db", db, "-q"};
  std::vector<std::string> second = {"-x", "LD_LIBRARY_PATH=" + libm_dir, DEBURR_BINARY};
  second.insert(second.end(), train.begin(), train.end());
  expect_refused(two_programs(train, second), db, "loads another libm than rank 0");
}

TEST_F(MpiFaults, ARankGivenAnotherJobIsRefusedAtStartUp) {
  const std::string db = path("refused.db");
  expect_refused(two_programs({"train", "--db", db, "--seed", "2", "-q"},
                              {DEBURR_BINARY, "train", "--db", db, "--seed", "3", "-q"}),
                 db, "was started with other arguments than rank 0");
}

TEST_F(MpiFaults, BadInputIsReportedOnceByRankZero) {
  const test::CommandResult r = test::run_mpirun(3, {"train", "--threads", "x"});
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(count_of(r.err, "deburr train: error: "), 1) << r.err;
  EXPECT_NE(r.err.find("'x' is not a whole number"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace deburr
