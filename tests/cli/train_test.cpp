// deburr train, resume and the query commands, as a user runs them: real
// processes, killed and interrupted, a reader beside a writer, a full disk.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/run_command.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"

namespace deburr {
namespace {

using test::run_deburr;

// What the progress log writes at --log-level debug (on standard error,
// which is no terminal in a test) for every generation training handed to
// storage; at info, the first, the last and one every 10 s.
const std::string kGenerationLogged = " debug generation ";

class Train : public test::TempDirTest {
 protected:
  std::string db(const std::string& name) { return dir + "/" + name; }

  // A small job: 10 generations of 20. A killed run's lease is ended by
  // test::expire_leases(), not waited out.
  std::vector<std::string> small_job(const std::string& path) {
    return {"train",         "--db", path,           "--seed", "5",
            "--generations", "10",   "--population", "20",     "--quiet"};
  }

  // The small job at 60 generations: a margin, so that a signal lands
  // before the run ends.
  std::vector<std::string> long_job(const std::string& path) {
    std::vector<std::string> args = small_job(path);
    args[6] = "60";
    return args;
  }

  // Starts the long job on `path`, committing each generation, and stops it
  // with SIGTERM once `stored` generations are stored.
  void interrupt_long_job(const std::string& path, int stored) {
    std::vector<std::string> args = long_job(path);
    args.insert(args.end(), {"--commit-interval", "0"});
    test::Background process = test::start_deburr(args);
    wait_for(path, "SELECT count(*) FROM generations", stored);
    kill(process.pid, SIGTERM);
    ASSERT_EQ(test::wait_deburr(process).status, 130);
  }

  // Waits until `query` on `path` returns a number >= `at_least`.
  void wait_for(const std::string& path, const std::string& query, int at_least) {
    if (!test::wait_for_count(path, query, at_least)) FAIL() << "timed out waiting for " << query;
  }
};

TEST_F(Train, TrainsStoresEveryIndividualAndAnswersQueries) {
  const std::string path = db("runs.db");
  test::CommandResult r = run_deburr(small_job(path));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("run 1 (default) in " + path, 0), 0u) << r.out;
  EXPECT_NE(r.out.find("best initial chromosome"), std::string::npos);
  EXPECT_NE(r.out.find("score (line)  burr removed  max burr left"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("trained rules (gen "), std::string::npos) << r.out;
  EXPECT_EQ(test::sql_value(path, "SELECT objective FROM runs"), "line");
  EXPECT_EQ(test::sql_value(path,
                            "SELECT count(*) FROM results WHERE removed_frac IS NULL OR "
                            "(fail_reason <> 'none' AND q <> 0)"),
            "0");
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM generations"), "11");
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM individuals"), "220");
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM results"), "220");
  // The writer inserts without SQLite's per-row checks: what it stored passes
  // them all the same (integrity_check checks the CHECK constraints).
  EXPECT_EQ(test::sql_value(path, "PRAGMA integrity_check"), "ok");
  EXPECT_TRUE(test::sql_rows(path, "PRAGMA foreign_key_check").empty());
  EXPECT_EQ(test::sql_value(path, "SELECT status || ' ' || stop_reason FROM runs"),
            "finished max_generations");
  EXPECT_EQ(test::sql_value(path, "SELECT max(evaluations) FROM generations"),
            "210");  // 20 + 10 x 19 (one elite)

  test::CommandResult runs = run_deburr({"runs", "--db", path, "--json"});
  ASSERT_EQ(runs.status, 0) << runs.err;
  nlohmann::json list = nlohmann::json::parse(runs.out);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["status"], "finished");
  EXPECT_EQ(list[0]["generations"], 11);
  EXPECT_EQ(list[0]["objective"], "line");
  EXPECT_GT(list[0]["best_removed_frac"].get<double>(), 0.4);
  EXPECT_GT(list[0]["best_max_burr_left"].get<double>(), 0);

  test::CommandResult show = run_deburr({"show", "1", "--db", path, "--json"});
  ASSERT_EQ(show.status, 0) << show.err;
  EXPECT_EQ(nlohmann::json::parse(show.out)["generations"].size(), 11u);
  test::CommandResult gen = run_deburr({"show", "default", "--db", path, "--gen", "3"});
  ASSERT_EQ(gen.status, 0) << gen.err;
  EXPECT_NE(gen.out.find("individual 19"), std::string::npos);

  test::CommandResult best = run_deburr({"best", "1", "--db", path, "--rules"});
  ASSERT_EQ(best.status, 0) << best.err;
  EXPECT_NE(best.out.find("X2d: change per control step"), std::string::npos);
  EXPECT_NE(best.out.find("[0.0015, inf)"), std::string::npos);  // B1 region 6
  nlohmann::json best_json =
      nlohmann::json::parse(run_deburr({"best", "1", "--db", path, "--json", "--rules"}).out);
  EXPECT_EQ(best_json["genes"].size(), 34u);
  EXPECT_GT(best_json["results"][0]["q"].get<double>(), 0);
  EXPECT_GT(best_json["results"][0]["removed_frac"].get<double>(), 0.5);
  EXPECT_NE(best.out.find("burr removed "), std::string::npos) << best.out;
  EXPECT_EQ(best_json["rules"].size(), 8u);
  // SQLite prints at most 16 significant digits: compare to that.
  const double stored_best =
      std::stod(test::sql_value(path, "SELECT printf('%.17g', max(best)) FROM generations"));
  EXPECT_NEAR(best_json["fitness"].get<double>(), stored_best, 1e-15 * stored_best);

  test::CommandResult csv = run_deburr({"export", "1", "--db", path, "--format", "csv"});
  ASSERT_EQ(csv.status, 0) << csv.err;
  EXPECT_EQ(test::count_lines(csv.out), 221);
  EXPECT_NE(csv.out.find(",time_term,q,count,"), std::string::npos);
  EXPECT_NE(csv.out.find(",max_burr_left,removed_frac,g1,"), std::string::npos);
  test::CommandResult one_gen =
      run_deburr({"export", "1", "--db", path, "--gen", "10", "--format", "json"});
  EXPECT_EQ(nlohmann::json::parse(one_gen.out)["individuals"].size(), 20u);
  EXPECT_EQ(run_deburr({"export", "1", "--db", path, "--gen", "10", "--json"}).out, one_gen.out);

  for (std::vector<std::string> bad : {std::vector<std::string>{"show", "99", "--db", path},
                                       {"show", "1", "--gen", "50", "--db", path},
                                       {"export", "1", "--format", "xml", "--db", path},
                                       {"runs", "--db", db("missing.db")},
                                       {"resume", "1", "--db", path},
                                       {"train", "--db", "", "--generations", "1"},
                                       {"train", "--db", ":memory:", "--generations", "1"}}) {
    test::CommandResult e = run_deburr(bad);
    EXPECT_EQ(e.status, 2) << bad[0] << " " << e.err;
    EXPECT_EQ(test::count_lines(e.err), 1) << e.err;
  }
}

TEST_F(Train, OneAndTwoThreadsStoreIdenticalResults) {
  std::vector<std::string> one = small_job(db("one.db")), two = small_job(db("two.db"));
  one.insert(one.end(), {"--threads", "1"});
  two.insert(two.end(), {"--threads", "2"});
  ASSERT_EQ(run_deburr(one).status, 0);
  ASSERT_EQ(run_deburr(two).status, 0);
  std::vector<std::string> a = test::run_content(db("one.db"), 1),
                           b = test::run_content(db("two.db"), 1);
  EXPECT_EQ(a.size(), 11u + 220u + 220u);
  EXPECT_EQ(a, b);
}

// Two processes that create one new results file at the same moment both
// get a working file: the schema is read and created under one write lock.
// Thirty trials: a process that dropped its own locks on the file (by
// closing a second descriptor of it) lost its commits in about 1 of 15.
TEST_F(Train, TwoTrainingsCreatingOneFileAtOnceBothSucceed) {
  for (int trial = 0; trial < 30; ++trial) {
    const std::string path = db("race-" + std::to_string(trial) + ".db");
    const std::vector<std::string> job = {"train", "--db", path, "--generations", "1", "--quiet"};
    test::Background a = test::start_deburr(job), b = test::start_deburr(job);
    const test::CommandResult ra = test::wait_deburr(a), rb = test::wait_deburr(b);
    EXPECT_EQ(ra.status, 0) << "trial " << trial << ": " << ra.err;
    EXPECT_EQ(rb.status, 0) << "trial " << trial << ": " << rb.err;
    EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM runs WHERE status = 'finished'"), "2");
  }
}

// Two resumes of one killed run at the same moment: one trains it, the
// other is refused with one line, and the run ends as if never stopped.
TEST_F(Train, TwoResumesOfOneRunAtOnceLetOneTrain) {
  const std::vector<std::string> job = {"train", "--db",         db("r.db"), "--generations",
                                        "60",    "--population", "30",       "--quiet"};
  std::vector<std::string> reference_job = job;
  reference_job[2] = db("reference.db");
  ASSERT_EQ(run_deburr(reference_job).status, 0);
  test::Background first = test::start_deburr(job);
  wait_for(db("r.db"), "SELECT count(*) FROM generations", 2);
  kill(first.pid, SIGKILL);
  test::wait_deburr(first);
  test::expire_leases(db("r.db"));
  // Stored as running, but its lease expired: runs says so.
  const nlohmann::json listed =
      nlohmann::json::parse(run_deburr({"runs", "--db", db("r.db"), "--json"}).out);
  EXPECT_EQ(listed[0]["status"], "running");
  EXPECT_EQ(listed[0]["lease"]["held"], false);
  EXPECT_EQ(listed[0].value("stale", false), true);  // the dashboard shows it so, as runs does
  EXPECT_LT(listed[0]["lease"]["expires_in"].get<double>(), 0);
  EXPECT_NE(run_deburr({"runs", "--db", db("r.db")}).out.find(" stale "), std::string::npos);

  const std::vector<std::string> resume = {"resume", "1", "--db", db("r.db"), "--quiet"};
  test::Background a = test::start_deburr(resume), b = test::start_deburr(resume);
  const test::CommandResult ra = test::wait_deburr(a), rb = test::wait_deburr(b);
  EXPECT_EQ((ra.status == 0) + (rb.status == 0), 1) << ra.err << rb.err;
  const test::CommandResult& refused = ra.status == 0 ? rb : ra;
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_EQ(test::count_lines(refused.err), 1) << refused.err;
  EXPECT_NE(refused.err.find("is being trained by"), std::string::npos) << refused.err;
  EXPECT_EQ(test::run_content(db("r.db"), 1), test::run_content(db("reference.db"), 1));
}

// Leases, not process checks: a killed run is held until its lease expires,
// however soon after the kill the resume comes.
TEST_F(Train, AKilledRunIsRefusedUntilItsLeaseExpires) {
  const std::vector<std::string> job = {"train", "--db",         db("r.db"), "--generations",
                                        "60",    "--population", "30",       "--quiet"};
  test::Background first = test::start_deburr(job);
  wait_for(db("r.db"), "SELECT count(*) FROM generations", 2);
  const int pid = first.pid;
  kill(pid, SIGKILL);
  test::wait_deburr(first);
  const test::CommandResult early = run_deburr({"resume", "1", "--db", db("r.db"), "--quiet"});
  EXPECT_EQ(early.status, 2);
  EXPECT_EQ(test::count_lines(early.err), 1) << early.err;
  EXPECT_NE(early.err.find("run 1 is being trained by"), std::string::npos) << early.err;
  EXPECT_NE(early.err.find(":" + std::to_string(pid) + ":"), std::string::npos) << early.err;
  test::expire_leases(db("r.db"));  // as if the 30 s had passed
  const test::CommandResult resumed = run_deburr({"resume", "1", "--db", db("r.db"), "--quiet"});
  EXPECT_EQ(resumed.status, 0) << resumed.err;
}

TEST_F(Train, KilledAtAnyMomentAndResumedEqualsAnUninterruptedRun) {
  ASSERT_EQ(run_deburr(small_job(db("reference.db"))).status, 0);
  const std::vector<std::string> reference = test::run_content(db("reference.db"), 1);

  // Each kill lands once the file shows a point of the run reached, while
  // the next generations are evaluated and committed.
  struct KillPoint {
    std::string what;
    int generations_stored;  // kill once this many are stored (0: once the run exists)
  };
  const KillPoint points[] = {{"before the first commit", 0},
                              {"after the first commit", 1},
                              {"between generations", 4},
                              {"past the middle of the run", 7},
                              {"near the end of the run", 10}};
  for (const KillPoint& point : points) {
    const std::string path = db("killed-" + std::to_string(&point - points) + ".db");
    test::Background process = test::start_deburr(small_job(path));
    if (point.generations_stored == 0) {
      wait_for(path, "SELECT count(*) FROM runs", 1);
    } else {
      wait_for(path, "SELECT count(*) FROM generations", point.generations_stored);
    }
    kill(process.pid, SIGKILL);
    test::wait_deburr(process);
    EXPECT_EQ(test::sql_value(path, "PRAGMA integrity_check"), "ok") << point.what;
    test::expire_leases(path);
    const std::string stored = test::sql_value(path, "SELECT count(*) FROM generations");
    // A late kill may come after the run finished.
    if (test::sql_value(path, "SELECT status FROM runs") != "finished") {
      test::CommandResult resumed = run_deburr({"resume", "1", "--db", path, "--quiet"});
      ASSERT_EQ(resumed.status, 0) << point.what << ": " << resumed.err;
    }
    EXPECT_EQ(test::run_content(path, 1), reference) << point.what << " (" << stored << " stored)";
    EXPECT_EQ(test::sql_value(path, "SELECT status FROM runs"), "finished");
  }
}

// A job of 8 generations of 12 on case1 with case2 held out for validation
// and case3 for testing.
std::string validated_job(const std::string& dir) {
  const std::string path = dir + "/validated.toml";
  test::write_file(path,
                   "seed = 5\ncases = [\"case1\"]\nvalidation = [\"case2\"]\ntest = [\"case3\"]\n"
                   "[es]\npopulation = 12\n[stop]\nmax_generations = 8\n");
  return path;
}

// The run's selected rules are its best on validation (the earliest
// generation's of equal ones); they are scored on the test set once at the
// end, and deburr validate scores them again to the same stored rows.
TEST_F(Train, AValidatedRunSelectsItsBestOnValidationAndValidateReproducesItsTestScores) {
  const std::string path = db("validated.db");
  const test::CommandResult r =
      run_deburr({"train", "--config", validated_job(dir), "--db", path, "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("on training, validation and test:"), std::string::npos) << r.out;
  const std::string selected = test::sql_value(
      path,
      "SELECT gen || ' ' || validation_best_index FROM generations ORDER BY validation_best "
      "DESC, gen LIMIT 1");
  const std::string by_training = test::sql_value(
      path, "SELECT gen || ' ' || idx FROM individuals ORDER BY fitness DESC, gen, idx LIMIT 1");
  const nlohmann::json best =
      nlohmann::json::parse(run_deburr({"best", "1", "--db", path, "--json"}).out);
  EXPECT_EQ(std::to_string(best["gen"].get<int>()) + " " + std::to_string(best["idx"].get<int>()),
            selected)
      << "training's best would be " << by_training;
  EXPECT_EQ(test::sql_value(path,
                            "SELECT gen || ' ' || idx || ' ' || count(*) FROM held_out_results "
                            "WHERE held_out_set = 'test'"),
            selected + " 1");
  const std::vector<std::string> stored = test::run_content(path, 1);
  const test::CommandResult validated = run_deburr({"validate", "1", "--db", path});
  ASSERT_EQ(validated.status, 0) << validated.err;
  EXPECT_NE(validated.out.find("test"), std::string::npos) << validated.out;
  EXPECT_EQ(test::run_content(path, 1), stored);
}

// Train's summary, validate, best and show print the selected rules on the
// three sets side by side, the same table, and their --json the same
// summary; runs says which fitness its best is and lists the validation best.
TEST_F(Train, AValidatedRunsFrontEndsShowTrainingValidationAndTestSideBySide) {
  const std::string path = db("validated.db");
  const test::CommandResult trained =
      run_deburr({"train", "--config", validated_job(dir), "--db", path, "--quiet"});
  ASSERT_EQ(trained.status, 0) << trained.err;
  const std::string table = trained.out.substr(trained.out.find("selected rules (generation"));
  EXPECT_NE(table.find("training - test: fitness"), std::string::npos) << table;
  EXPECT_NE(table.find("\n  validation case2 "), std::string::npos) << table;
  EXPECT_NE(table.find("\n  test case3 "), std::string::npos) << table;
  const test::CommandResult best = run_deburr({"best", "1", "--db", path});
  EXPECT_NE(best.out.find(table), std::string::npos) << best.out;
  const test::CommandResult show = run_deburr({"show", "1", "--db", path});
  EXPECT_NE(show.out.find(table), std::string::npos) << show.out;
  const test::CommandResult validated = run_deburr({"validate", "1", "--db", path});
  EXPECT_NE(validated.out.find(table), std::string::npos) << validated.out;

  auto json_of = [&](std::vector<std::string> args) {
    args.insert(args.end(), {"--db", path, "--json"});
    return nlohmann::json::parse(run_deburr(args).out);
  };
  const nlohmann::json best_json = json_of({"best", "1"});
  const nlohmann::json& held_out = best_json["held_out"];
  EXPECT_EQ(held_out["gen"], best_json["gen"]);
  EXPECT_EQ(held_out["validation"]["workpieces"], 1);
  EXPECT_TRUE(held_out["training"]["feasible"].is_null());  // no constraints
  EXPECT_EQ(json_of({"show", "1"})["held_out"], held_out);
  const nlohmann::json listed = json_of({"runs"})[0];
  EXPECT_EQ(listed["validation_best"], held_out["validation"]["fitness"]);

  const std::string runs = run_deburr({"runs", "--db", path}).out;
  EXPECT_NE(runs.find(" validation "), std::string::npos) << runs;
  EXPECT_NE(runs.find(fmt::format(" {:.6f} ", listed["validation_best"].get<double>())),
            std::string::npos)
      << runs;
  EXPECT_NE(runs.find("best, removed, left mm: the best training fitness"), std::string::npos)
      << runs;
}

// Killed at any of its generations and resumed, a run with validation and
// test sets stores what the uninterrupted run stores, its test scores too.
TEST_F(Train, AValidatedRunKilledAndResumedEqualsAnUninterruptedRun) {
  const std::string job = validated_job(dir);
  ASSERT_EQ(run_deburr({"train", "--config", job, "--db", db("reference.db"), "--quiet"}).status,
            0);
  const std::vector<std::string> reference = test::run_content(db("reference.db"), 1);
  for (int stored : {1, 4}) {
    const std::string path = db("killed-" + std::to_string(stored) + ".db");
    test::Background process = test::start_deburr(
        {"train", "--config", job, "--db", path, "--commit-interval", "0", "--quiet"});
    wait_for(path, "SELECT count(*) FROM generations", stored);
    kill(process.pid, SIGKILL);
    test::wait_deburr(process);
    test::expire_leases(path);
    if (test::sql_value(path, "SELECT status FROM runs") != "finished") {
      const test::CommandResult resumed = run_deburr({"resume", "1", "--db", path, "--quiet"});
      ASSERT_EQ(resumed.status, 0) << resumed.err;
    }
    EXPECT_EQ(test::run_content(path, 1), reference) << "killed after " << stored;
  }
}

// A job whose passes all stop early (max_count 50), so that a generation of
// 600 is quick to evaluate and slow to store.
std::string storage_heavy_job(const std::string& dir, int generations) {
  const std::string path = dir + "/heavy.toml";
  test::write_file(path, "seed = 9\n[es]\npopulation = 600\n[stop]\nmax_generations = " +
                             std::to_string(generations) + "\n[settings]\nmax_count = 50\n");
  return path;
}

TEST_F(Train, KilledDuringACommitAndResumedEqualsAnUninterruptedRun) {
  // Long enough (about 0.4 s of training) that a later attempt's kill still
  // lands in the run; one that comes after its end has nothing to resume.
  const std::string job = storage_heavy_job(dir, 12);
  int killed_in_the_run = 0;
  ASSERT_EQ(run_deburr({"train", "--config", job, "--db", db("reference.db"), "--quiet"}).status,
            0);
  const std::vector<std::string> reference = test::run_content(db("reference.db"), 1);
  for (int attempt = 0; attempt < 3; ++attempt) {
    const std::string path = db("commit-" + std::to_string(attempt) + ".db");
    const std::string wal = path + "-wal";
    test::Background process =
        test::start_deburr({"train", "--config", job, "--db", path, "--quiet"});
    // The run stored first, so that the commit killed is a generation's,
    // later ones on later attempts.
    wait_for(path, "SELECT count(*) FROM runs", 1);
    wait_for(path, "SELECT count(*) FROM generations", attempt);
    // The write-ahead log grows while a generation is written: kill then.
    struct stat info {};
    off_t size = stat(wal.c_str(), &info) == 0 ? info.st_size : 0;
    for (int i = 0; i < 200000; ++i) {
      if (stat(wal.c_str(), &info) == 0 && info.st_size > size) break;
      std::this_thread::sleep_for(std::chrono::microseconds(20));
    }
    kill(process.pid, SIGKILL);
    test::wait_deburr(process);
    EXPECT_EQ(test::sql_value(path, "PRAGMA integrity_check"), "ok");
    test::expire_leases(path);
    if (test::sql_value(path, "SELECT status FROM runs") != "finished") {
      ++killed_in_the_run;
      test::CommandResult resumed = run_deburr({"resume", "1", "--db", path, "--quiet"});
      ASSERT_EQ(resumed.status, 0) << resumed.err;
    }
    EXPECT_EQ(test::run_content(path, 1), reference) << "attempt " << attempt;
  }
  EXPECT_GT(killed_in_the_run, 0);
}

// SIGTERM and SIGINT commit every generation evaluated before them. With a
// commit interval longer than the run, nothing is committed before the
// signal, and then exactly the generations the progress log reported.
TEST_F(Train, SigtermAndSigintCommitEveryEvaluatedGenerationAndMarkTheRunInterrupted) {
  ASSERT_EQ(run_deburr(long_job(db("reference.db"))).status, 0);
  const std::vector<std::string> reference = test::run_content(db("reference.db"), 1);
  for (int signal : {SIGTERM, SIGINT}) {
    const std::string path = db("signal-" + std::to_string(signal) + ".db");
    std::vector<std::string> args = long_job(path);
    args.pop_back();  // --quiet: the progress log tells the generations evaluated
    args.insert(args.end(), {"--commit-interval", "3600", "--log-level", "debug"});
    test::Background process = test::start_deburr(args);
    ASSERT_TRUE(test::wait_for_output(process, kGenerationLogged, 3));
    EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM generations"), "0");
    kill(process.pid, signal);
    test::CommandResult stopped = test::wait_deburr(process);
    EXPECT_EQ(stopped.status, 130) << stopped.err;
    EXPECT_NE(stopped.err.find("deburr resume 1 --db " + path), std::string::npos) << stopped.err;
    EXPECT_EQ(test::sql_value(path, "SELECT status || ' ' || stop_reason FROM runs"),
              "interrupted interrupted");
    const int stored = std::stoi(test::sql_value(path, "SELECT count(*) FROM generations"));
    EXPECT_GE(stored, 3);
    EXPECT_EQ(stored, test::count_of(stopped.err, kGenerationLogged)) << stopped.err;
    if (stored < 61) {
      ASSERT_EQ(run_deburr({"resume", "1", "--db", path, "--quiet"}).status, 0);
    }
    EXPECT_EQ(test::run_content(path, 1), reference);
    test::CommandResult again = run_deburr({"resume", "1", "--db", path});
    EXPECT_EQ(again.status, 2);
    EXPECT_NE(again.err.find("is finished"), std::string::npos) << again.err;
  }
}

// A kill -9 loses the generations waiting for their commit, and nothing
// committed before them. Resumed with a commit interval longer than the run,
// the session killed keeps none of the generations it evaluated, and the run
// exactly what it had; the next resume evaluates them again, and the run's
// results are an uninterrupted run's, byte for byte.
TEST_F(Train, AKillLosesOnlyTheGenerationsWaitingForTheirCommitAndResumeRecomputesThem) {
  ASSERT_EQ(run_deburr(long_job(db("reference.db"))).status, 0);
  const std::string path = db("killed.db");
  interrupt_long_job(path, 3);
  const std::string stored = test::sql_value(path, "SELECT count(*) FROM generations");

  test::Background process = test::start_deburr(
      {"resume", "1", "--db", path, "--commit-interval", "3600", "--log-level", "debug"});
  ASSERT_TRUE(test::wait_for_output(process, kGenerationLogged, 5));
  kill(process.pid, SIGKILL);
  test::wait_deburr(process);
  test::expire_leases(path);
  EXPECT_EQ(test::sql_value(path, "PRAGMA integrity_check"), "ok");
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM generations"), stored);
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM individuals"),
            std::to_string(20 * std::stoi(stored)));

  ASSERT_EQ(run_deburr({"resume", "1", "--db", path, "--quiet"}).status, 0);
  const std::vector<std::string> csv = {"export", "1", "--format", "csv", "--db"};
  auto exported = [&](const std::string& file) {
    std::vector<std::string> args = csv;
    args.push_back(file);
    return run_deburr(args).out;
  };
  EXPECT_EQ(exported(path), exported(db("reference.db")));
  EXPECT_EQ(test::run_content(path, 1), test::run_content(db("reference.db"), 1));
}

// After a resume, the closing line divided the whole run's evaluations by
// the resumed session's time: it says how many this session made.
TEST_F(Train, AResumeSaysWhichOfTheRunsEvaluationsItMade) {
  const std::string path = db("resumed.db");
  interrupt_long_job(path, 3);
  const long before = std::stol(test::sql_value(path, "SELECT max(evaluations) FROM generations"));
  const test::CommandResult resumed = run_deburr({"resume", "1", "--db", path, "--quiet"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  const long total = 20 + 60 * 19;  // one elite carried over each generation
  EXPECT_NE(resumed.out.find(fmt::format(
                "after generation 60 (max_generations): {} evaluations, {} of them in this "
                "session's ",
                total, total - before)),
            std::string::npos)
      << resumed.out;
  // A run trained in one session says it once.
  const test::CommandResult whole = run_deburr(small_job(db("whole.db")));
  EXPECT_NE(whole.out.find("after generation 10 (max_generations): 210 evaluations in "),
            std::string::npos)
      << whole.out;
}

TEST_F(Train, AnInterruptCutsALongGenerationShortAndASecondStopsAtOnce) {
  // Generation 1 is 1,499 evaluations, seconds of work: the interrupt sent as
  // soon as generation 0 is stored lands inside it.
  auto job = [&](const std::string& path) {
    return std::vector<std::string>{"train", "--db",         path,   "--seed",
                                    "3",     "--population", "1500", "--generations",
                                    "1",     "--threads",    "2",    "--quiet"};
  };
  ASSERT_EQ(run_deburr(job(db("reference.db"))).status, 0);
  const std::string path = db("cut.db");
  test::Background process = test::start_deburr(job(path));
  wait_for(path, "SELECT count(*) FROM generations", 1);
  kill(process.pid, SIGINT);
  test::CommandResult stopped = test::wait_deburr(process);
  EXPECT_EQ(stopped.status, 130) << stopped.err;
  EXPECT_NE(stopped.err.find("generation 1 was cut short by the interrupt and discarded"),
            std::string::npos)
      << stopped.err;
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM generations"), "1");
  EXPECT_EQ(test::sql_value(path, "SELECT status FROM runs"), "interrupted");
  ASSERT_EQ(run_deburr({"resume", "1", "--db", path, "--quiet"}).status, 0);
  EXPECT_EQ(test::run_content(path, 1), test::run_content(db("reference.db"), 1));

  // A second interrupt ends the program at once: by the signal, or with 130
  // if the first had already stopped it. Either way resume ends identical.
  const std::string twice = db("twice.db");
  process = test::start_deburr(job(twice));
  wait_for(twice, "SELECT count(*) FROM generations", 1);
  kill(process.pid, SIGINT);
  kill(process.pid, SIGINT);
  stopped = test::wait_deburr(process);
  EXPECT_TRUE(stopped.status == -1 || stopped.status == 130) << stopped.status << stopped.err;
  EXPECT_EQ(test::sql_value(twice, "PRAGMA integrity_check"), "ok");
  if (stopped.status == -1) {  // the run's owner is gone: once its lease ends, the run is stale
    test::expire_leases(twice);
    EXPECT_NE(run_deburr({"runs", "--db", twice}).out.find(" stale "), std::string::npos);
  }
  ASSERT_EQ(run_deburr({"resume", "1", "--db", twice, "--quiet"}).status, 0);
  EXPECT_EQ(test::run_content(twice, 1), test::run_content(db("reference.db"), 1));
}

TEST_F(Train, ReadersQueryWhileARunIsWriting) {
  const std::string path = db("busy.db");
  test::Background writer =
      test::start_deburr({"train", "--db", path, "--seed", "2", "--generations", "400", "--quiet"});
  wait_for(path, "SELECT count(*) FROM generations", 1);
  int queries = 0;
  for (;;) {
    for (std::vector<std::string> query : {std::vector<std::string>{"runs", "--db", path},
                                           {"show", "1", "--db", path, "--json"},
                                           {"export", "1", "--db", path, "--format", "csv"},
                                           {"best", "1", "--db", path}}) {
      test::CommandResult r = run_deburr(query);
      EXPECT_EQ(r.status, 0) << query[0] << ": " << r.err;
      EXPECT_EQ(r.err.find("locked"), std::string::npos) << r.err;
      ++queries;
    }
    if (test::sql_value(path, "SELECT status FROM runs") != "running") break;
  }
  EXPECT_EQ(test::wait_deburr(writer).status, 0);
  EXPECT_GE(queries, 8);
}

TEST_F(Train, AResultsFileInAReadOnlyFolderCanBeQueried) {
  const std::string folder = dir + "/archive";
  std::filesystem::create_directory(folder);
  const std::string path = folder + "/runs.db";
  ASSERT_EQ(run_deburr(small_job(path)).status, 0);
  // A read-only bind mount: root ignores permission bits.
  if (mount(folder.c_str(), folder.c_str(), nullptr, MS_BIND, nullptr) != 0 ||
      mount(nullptr, folder.c_str(), nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr) != 0) {
    GTEST_SKIP() << "cannot mount a read-only folder here (needs root)";
  }
  const std::string before = test::read_file(path);
  std::vector<test::CommandResult> results;
  for (std::vector<std::string> query : {std::vector<std::string>{"runs", "--db", path},
                                         {"show", "1", "--db", path},
                                         {"best", "1", "--db", path, "--json"},
                                         {"export", "1", "--db", path, "--format", "csv"}}) {
    results.push_back(run_deburr(query));
  }
  test::CommandResult train = run_deburr(small_job(path));
  std::vector<std::string> files;  // no -shm or -wal made beside it
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    files.push_back(entry.path().filename().string());
  }
  umount(folder.c_str());
  for (const test::CommandResult& r : results) EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(results[2].out.find("\"fitness\""), std::string::npos);
  EXPECT_EQ(train.status, 2);
  EXPECT_EQ(test::count_lines(train.err), 1) << train.err;
  EXPECT_NE(train.err.find("read-only"), std::string::npos) << train.err;
  EXPECT_EQ(test::read_file(path), before);
  EXPECT_EQ(files, std::vector<std::string>{"runs.db"});
}

TEST_F(Train, AFullDiskStopsWithOneLineAndKeepsWhatWasStored) {
  const std::string mount_point = dir + "/small";
  std::filesystem::create_directory(mount_point);
  if (mount("tmpfs", mount_point.c_str(), "tmpfs", 0, "size=400k") != 0) {
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root)";
  }
  const std::string job = storage_heavy_job(dir, 6);
  const std::string path = mount_point + "/full.db";
  // Each generation committed as soon as the writer is free, so that the
  // first commits fit before the disk fills (a group of several of these
  // generations would not, and the test would depend on how fast they come).
  test::CommandResult full =
      run_deburr({"train", "--config", job, "--db", path, "--quiet", "--commit-interval", "0"});
  EXPECT_EQ(full.status, 2);
  EXPECT_EQ(test::count_lines(full.err), 1) << full.err;
  EXPECT_NE(full.err.find("disk full"), std::string::npos) << full.err;
  EXPECT_EQ(test::sql_value(path, "PRAGMA integrity_check"), "ok");
  const int stored = std::stoi(test::sql_value(path, "SELECT count(*) FROM generations"));
  EXPECT_GE(stored, 1);
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM individuals"),
            std::to_string(600 * stored));
  // With room again, the run resumes and ends as an uninterrupted one.
  ASSERT_EQ(mount("tmpfs", mount_point.c_str(), "tmpfs", MS_REMOUNT, "size=64m"), 0);
  test::CommandResult resumed = run_deburr({"resume", "1", "--db", path, "--quiet"});
  EXPECT_EQ(resumed.status, 0) << resumed.err;
  ASSERT_EQ(run_deburr({"train", "--config", job, "--db", db("reference.db"), "--quiet"}).status,
            0);
  EXPECT_EQ(test::run_content(path, 1), test::run_content(db("reference.db"), 1));
  umount2(mount_point.c_str(), MNT_DETACH);
}

// The progress line was about 118 characters: on an 80-column terminal it
// wrapped, and each redraw, which returns to the start of the last row
// only, left a row behind. It is cut to the terminal's width.
TEST_F(Train, OnANarrowTerminalTheProgressLineFitsItsWidth) {
  const test::CommandResult r =
      test::run_deburr_on_terminal({"train", "--db", db("narrow.db"), "--generations", "20"}, 60);
  ASSERT_EQ(r.status, 0) << r.err;
  int drawn = 0;
  std::size_t from = 0;
  while ((from = r.err.find("\rgeneration ", from)) != std::string::npos) {
    ++from;
    const std::size_t end = r.err.find_first_of("\r\n\033", from);
    EXPECT_LE(r.err.substr(from, end - from).size(), 59u) << r.err.substr(from, end - from);
    ++drawn;
  }
  EXPECT_GT(drawn, 0) << r.err;
}

// In a log, training wrote a line per generation (3,000 for a job of
// 3,000): it writes the first, one every 10 s and the last, the one an
// interrupt stopped after too; --log-level debug writes every one.
TEST_F(Train, ALogHoldsTheFirstAndTheLastGenerationNotEveryOne) {
  const std::vector<std::string> job = {"train", "--generations", "100", "--population", "10"};
  auto logged = [&](const std::string& path, std::vector<std::string> extra) {
    std::vector<std::string> args = job;
    args.insert(args.end(), {"--db", path});
    args.insert(args.end(), extra.begin(), extra.end());
    const test::CommandResult r = run_deburr(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.err;
  };
  const std::string log = logged(db("info.db"), {});
  const int lines = test::count_of(log, " info generation ");
  EXPECT_GE(lines, 2);
  EXPECT_LT(lines, 101) << log;  // a line every 10 s: 101 would take 1,000 s
  EXPECT_NE(log.find(" info generation 0/100  best "), std::string::npos) << log;
  EXPECT_NE(log.find(" info generation 100/100  best "), std::string::npos) << log;
  EXPECT_EQ(test::count_of(logged(db("debug.db"), {"--log-level", "debug"}), kGenerationLogged),
            101);

  // An interrupt: the last line is the last generation stored.
  const std::string path = db("interrupted.db");
  std::vector<std::string> args = long_job(path);
  args.pop_back();  // --quiet
  args.insert(args.end(), {"--commit-interval", "0"});
  test::Background process = test::start_deburr(args);
  wait_for(path, "SELECT count(*) FROM generations", 3);
  kill(process.pid, SIGTERM);
  const test::CommandResult stopped = test::wait_deburr(process);
  ASSERT_EQ(stopped.status, 130) << stopped.err;
  const int last = std::stoi(test::sql_value(path, "SELECT max(gen) FROM generations"));
  const std::size_t at = stopped.err.rfind(" info generation ");
  ASSERT_NE(at, std::string::npos) << stopped.err;
  EXPECT_EQ(stopped.err.substr(at, 22 + std::to_string(last).size()),
            " info generation " + std::to_string(last) + "/60  ")
      << stopped.err;
}

// The optimizer could only be set in a job file: --optimizer sets it.
TEST_F(Train, OptimizerFromTheCommandLineTrainsAsFromAJobFile) {
  const std::string job = dir + "/cmaes.toml";
  test::write_file(job, "optimizer = \"cmaes\"\n");
  const std::vector<std::string> small = {"--generations", "3", "--seed", "4", "--quiet"};
  auto trained = [&](const std::string& path, std::vector<std::string> choice) {
    std::vector<std::string> args = {"train", "--db", path};
    args.insert(args.end(), choice.begin(), choice.end());
    args.insert(args.end(), small.begin(), small.end());
    EXPECT_EQ(run_deburr(args).status, 0);
    return test::run_content(path, 1);
  };
  EXPECT_EQ(trained(db("flag.db"), {"--optimizer", "cmaes"}),
            trained(db("file.db"), {"--config", job}));
  EXPECT_EQ(test::sql_value(db("flag.db"), "SELECT optimizer FROM runs"), "cmaes");
  EXPECT_NE(test::sql_value(db("flag.db"), "SELECT job_given FROM runs").find("--optimizer cmaes"),
            std::string::npos);
  // Over a job file's choice, and with --population sizing its population.
  trained(db("over.db"), {"--config", job, "--optimizer", "es", "--population", "12"});
  EXPECT_EQ(test::sql_value(db("over.db"),
                            "SELECT optimizer || ' ' || count(*) FROM runs JOIN "
                            "individuals ON gen = 0"),
            "es 12");
  const test::CommandResult bad = run_deburr({"train", "--optimizer", "pso", "--db", db("bad.db")});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--optimizer: pso not in {es,cmaes}"), std::string::npos) << bad.err;
}

TEST_F(Train, JobFilesFromTheCommandLine) {
  test::CommandResult defaults = run_deburr({"train", "--print-default-job"});
  ASSERT_EQ(defaults.status, 0);
  EXPECT_NE(defaults.out.find("[settings]"), std::string::npos);
  const std::string job = dir + "/job.toml";
  test::write_file(job, defaults.out);
  test::CommandResult trained =
      run_deburr({"train", "--config", job, "--db", db("j.db"), "--generations", "1", "--quiet"});
  ASSERT_EQ(trained.status, 0) << trained.err;
  EXPECT_NE(test::sql_value(db("j.db"), "SELECT job_given FROM runs").find("--generations 1"),
            std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(test::sql_value(
                db("j.db"), "SELECT job_resolved FROM runs"))["stop"]["max_generations"],
            1);

  test::write_file(job, "name = \"x\"\n[es]\npopulation = 0\n");
  test::CommandResult bad = run_deburr({"train", "--config", job, "--db", db("bad.db")});
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(test::count_lines(bad.err), 1);
  EXPECT_NE(bad.err.find("job.toml:3: es.population = 0 is out of range"), std::string::npos)
      << bad.err;
  EXPECT_FALSE(std::filesystem::exists(db("bad.db")));  // nothing was created
  test::CommandResult missing = run_deburr({"train", "--config", dir + "/none.toml"});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("cannot read job file"), std::string::npos);
}

TEST_F(Train, CmaesKilledAndResumedEqualsAnUninterruptedRun) {
  const std::string job = dir + "/cma.toml";
  test::write_file(job, "optimizer = \"cmaes\"\nseed = 12\n[stop]\nmax_generations = 40\n");
  ASSERT_EQ(run_deburr({"train", "--config", job, "--db", db("ref.db"), "--quiet"}).status, 0);
  const std::string path = db("killed.db");
  test::Background process =
      test::start_deburr({"train", "--config", job, "--db", path, "--quiet"});
  wait_for(path, "SELECT count(*) FROM generations", 10);
  kill(process.pid, SIGKILL);
  test::wait_deburr(process);
  test::expire_leases(path);
  ASSERT_EQ(run_deburr({"resume", "1", "--db", path, "--quiet"}).status, 0);
  EXPECT_EQ(test::run_content(path, 1), test::run_content(db("ref.db"), 1));
  EXPECT_EQ(test::sql_value(path, "SELECT optimizer FROM runs"), "cmaes");
}

}  // namespace
}  // namespace deburr
