// RunStore: the lease on a run, on a clock the test moves on; results that
// round-trip, and generations stored in groups.
#include "storage/run_store.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "support/generations.hpp"
#include "support/run_command.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"
#include "support/test_clock.hpp"

namespace deburr {
namespace {

class Store : public test::TempDirTest {
 protected:
  test::TestClock clock;
};

// A run of one case in `store`, held by `lease`.
std::int64_t new_run(RunStore& store, const Lease& lease) {
  return store.create_run({"x", "es", "line", 1, "", "{}", {"case1"}, "t", 1}, lease);
}

// A generation of one individual with `result` on the one case.
StoredGeneration one_individual(const EvaluationResult& result) {
  StoredGeneration generation;
  generation.individuals.emplace_back().results = {result};
  generation.evaluated = generation.evaluations = 1;
  generation.optimizer_state = nlohmann::json::object();
  return generation;
}

TEST_F(Store, ARunIsHeldByItsLeaseUntilItEnds) {
  Database db(dir + "/owner.db", Database::Access::write);
  RunStore store(db, clock);
  const Lease lease = new_lease({});
  const std::int64_t id = new_run(store, lease);
  RunInfo run = store.find_run(std::to_string(id));
  EXPECT_EQ(run.lease_owner, lease.owner);
  EXPECT_TRUE(run.lease_held());
  EXPECT_DOUBLE_EQ(*run.lease_left, 30);
  EXPECT_DOUBLE_EQ(*run.heartbeat_age, 0);
  clock.advance(4);
  run = store.find_run(std::to_string(id));
  EXPECT_DOUBLE_EQ(*run.lease_left, 26);
  EXPECT_DOUBLE_EQ(*run.heartbeat_age, 4);
  store.set_status(id, RunStatus::interrupted, "interrupted", lease);
  run = store.find_run(std::to_string(id));
  EXPECT_EQ(run.lease_owner, "");
  EXPECT_FALSE(run.lease_held());
  const Lease next = new_lease({});
  EXPECT_NE(next.owner, lease.owner);
  store.claim(id, 2, next, [](const RunInfo&) {});
  EXPECT_EQ(store.find_run(std::to_string(id)).lease_owner, next.owner);
  EXPECT_TRUE(store.renew(id, next).held);
  EXPECT_FALSE(store.renew(id, lease).held);  // the old holder holds nothing
}

TEST_F(Store, AnOwnerTokenNamesTheHostThePidAndARandomPart) {
  const Lease lease = new_lease({});
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  EXPECT_EQ(lease.owner.rfind(std::string(host) + ":" + std::to_string(getpid()) + ":", 0), 0u)
      << lease.owner;
  EXPECT_EQ(lease.owner.size() - lease.owner.rfind(':') - 1, 16u) << lease.owner;
}

// A renewal holds the run for another timeout from the time of the renewal,
// and the heartbeat is that time.
TEST_F(Store, ARenewalMovesTheExpiryOnFromItsOwnTime) {
  Database db(dir + "/renew.db", Database::Access::write);
  RunStore store(db, clock);
  const Lease lease = new_lease({});
  const std::int64_t id = new_run(store, lease);
  clock.advance(29.999);
  ASSERT_TRUE(store.renew(id, lease).held);
  const RunInfo run = store.find_run(std::to_string(id));
  EXPECT_DOUBLE_EQ(*run.lease_left, 30);
  EXPECT_DOUBLE_EQ(*run.heartbeat_age, 0);
  EXPECT_EQ(
      test::sql_value(db.path(), "SELECT printf('%.3f', heartbeat_at - 1704067200) FROM runs"),
      "29.999");
  clock.advance(29.999);
  EXPECT_TRUE(store.find_run(std::to_string(id)).lease_held());
}

TEST_F(Store, ALiveLeaseRefusesAClaimAndAnExpiredOneIsTakenOver) {
  Database db(dir + "/lease.db", Database::Access::write);
  RunStore store(db, clock);
  const Lease first = new_lease({});
  const std::int64_t id = new_run(store, first);
  const Lease second = new_lease({});
  clock.advance(29.999);  // the last millisecond of the lease
  try {
    store.claim(id, 1, second, [](const RunInfo&) {});
    ADD_FAILURE() << "a claim of a held run passed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is being trained by " + first.owner), std::string::npos)
        << e.what();
  }
  clock.advance(0.001);  // the lease expires
  EXPECT_FALSE(store.find_run(std::to_string(id)).lease_held());
  EXPECT_FALSE(store.renew(id, first).held);  // an expired lease is never renewed
  store.claim(id, 1, second, [](const RunInfo&) {});
  EXPECT_EQ(store.find_run(std::to_string(id)).lease_owner, second.owner);
}

// Fencing: a holder whose lease expired writes nothing, even before another
// takes the run over, and its status change is refused too.
TEST_F(Store, AHolderPastItsLeaseCannotWrite) {
  Database db(dir + "/fence.db", Database::Access::write);
  RunStore store(db, clock);
  const Lease lease = new_lease({});
  const std::int64_t id = new_run(store, lease);
  StoredGeneration generation = one_individual(EvaluationResult{});
  clock.advance(29.999);
  store.write_generations(id, {&generation, 1}, std::nullopt, lease);
  clock.advance(0.001);
  ++generation.gen;
  EXPECT_THROW(store.write_generations(id, {&generation, 1}, std::nullopt, lease), LeaseLost);
  EXPECT_THROW(store.set_store_seconds(id, {0, 0, 1.0}, lease), LeaseLost);
  EXPECT_THROW(store.set_status(id, RunStatus::finished, "max_generations", lease), LeaseLost);
  EXPECT_EQ(store.generations(id).size(), 1u);
  EXPECT_EQ(store.find_run(std::to_string(id)).status, RunStatus::running);
  EXPECT_FALSE(store.generations(id)[0].store_seconds);
}

// Fencing after a takeover: the old holder's commit is refused, the new
// holder's stored.
TEST_F(Store, AStaleHolderCannotWriteOnceAnotherTookTheRunOver) {
  Database db(dir + "/takeover.db", Database::Access::write);
  RunStore store(db, clock);
  const Lease stale = new_lease({});
  const std::int64_t id = new_run(store, stale);
  clock.advance(30);
  const Lease next = new_lease({});
  store.claim(id, 1, next, [](const RunInfo&) {});
  StoredGeneration generation = one_individual(EvaluationResult{});
  EXPECT_THROW(store.write_generations(id, {&generation, 1}, std::nullopt, stale), LeaseLost);
  EXPECT_FALSE(store.renew(id, stale).held);
  EXPECT_EQ(store.generations(id).size(), 0u);
  store.write_generations(id, {&generation, 1}, std::nullopt, next);
  EXPECT_EQ(store.generations(id).size(), 1u);
  EXPECT_EQ(store.find_run(std::to_string(id)).lease_owner, next.owner);
}

// The text columns hold the store's clock's time as SQLite's
// strftime('%Y-%m-%dT%H:%M:%fZ') writes it: UTC, to the millisecond.
TEST_F(Store, TimesAreStoredAsTheStoresClockReadsThem) {
  Database db(dir + "/times.db", Database::Access::write);
  EXPECT_EQ(stored_time(test::TestClock::kStart + std::chrono::microseconds(61250999)),
            test::sql_value(db.path(),
                            "SELECT strftime('%Y-%m-%dT%H:%M:%fZ', 1704067261.25, 'unixepoch')"));
  RunStore store(db, clock);
  const Lease lease = new_lease({});
  clock.advance(1.5);
  const std::int64_t id = new_run(store, lease);
  store.add_session(id, {0, "threads", 1, 1, ""}, lease);
  clock.advance(0.25);
  const StoredGeneration generation = one_individual(EvaluationResult{});
  store.write_generations(id, {&generation, 1}, std::nullopt, lease);
  clock.advance(20);
  store.set_status(id, RunStatus::finished, "max_generations", lease);
  const RunInfo run = store.find_run(std::to_string(id));
  EXPECT_EQ(run.started_at, "2024-01-01T00:00:01.500Z");
  EXPECT_EQ(run.sessions.at(0).started_at, "2024-01-01T00:00:01.500Z");
  EXPECT_EQ(test::sql_value(db.path(), "SELECT committed_at FROM generations"),
            "2024-01-01T00:00:01.750Z");
  EXPECT_EQ(run.updated_at, "2024-01-01T00:00:21.750Z");
  EXPECT_EQ(run.ended_at, "2024-01-01T00:00:21.750Z");
}

// Generations of 1, 37 and 150 individuals on 2 cases, stored one commit
// each and all in one: full insert statements and remainders of many sizes.
TEST_F(Store, AGroupStoresWhatOneCommitPerGenerationStores) {
  const std::string path = dir + "/group.db";
  Database db(path, Database::Access::write);
  RunStore store(db);
  const std::vector<StoredGeneration> generations = {test::synthetic_generation(0, 1, 2),
                                                     test::synthetic_generation(1, 37, 2),
                                                     test::synthetic_generation(2, 150, 2)};
  const Lease lease = new_lease({});
  const std::int64_t one_each = new_run(store, lease);
  for (const StoredGeneration& generation : generations) {
    store.write_generations(one_each, {&generation, 1}, std::nullopt, lease);
  }
  const std::int64_t grouped = new_run(store, lease);
  store.write_generations(grouped, generations, std::nullopt, lease);
  EXPECT_EQ(test::run_content(path, static_cast<int>(grouped)),
            test::run_content(path, static_cast<int>(one_each)));
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM results WHERE run_id = 2"), "376");
  // A commit's time is shared equally by its generations.
  store.set_store_seconds(grouped, {0, 2, 0.3}, lease);
  EXPECT_EQ(test::sql_value(path,
                            "SELECT group_concat(store_seconds) FROM generations "
                            "WHERE run_id = 2"),
            "0.1,0.1,0.1");
}

// A generation's best scores are stored as given and read back in its
// summary and in full; one without them (as a generation stored before
// schema 8 kept them) stores NULL and reads back none.
TEST_F(Store, AGenerationsBestScoresReadBackAndNoneAreNull) {
  const std::string path = dir + "/scores.db";
  Database db(path, Database::Access::write);
  RunStore store(db);
  const Lease lease = new_lease({});
  const std::int64_t id = new_run(store, lease);
  StoredGeneration with = one_individual(EvaluationResult{});
  with.best_scores = CaseScoreSummary{2.5, -1.25, 0.125};
  StoredGeneration without = one_individual(EvaluationResult{});
  without.gen = 1;
  const std::vector<StoredGeneration> both = {with, without};
  store.write_generations(id, both, std::nullopt, lease);
  EXPECT_EQ(test::sql_rows(path,
                           "SELECT quote(best_mean_score), quote(best_min_score), "
                           "quote(best_cvar_score) FROM generations ORDER BY gen"),
            (std::vector<std::string>{"2.5|-1.25|0.125", "NULL|NULL|NULL"}));
  const std::vector<GenerationSummary> summaries = store.generations(id);
  ASSERT_EQ(summaries.size(), 2u);
  ASSERT_TRUE(summaries[0].best_scores);
  EXPECT_EQ(summaries[0].best_scores->mean, 2.5);
  EXPECT_EQ(summaries[0].best_scores->min, -1.25);
  EXPECT_EQ(summaries[0].best_scores->cvar, 0.125);
  EXPECT_FALSE(summaries[1].best_scores);
  const StoredGeneration back = store.load_generation(id, 0, 1);
  ASSERT_TRUE(back.best_scores);
  EXPECT_EQ(back.best_scores->cvar, 0.125);
  EXPECT_EQ(back.optimizer_state, with.optimizer_state);
  EXPECT_FALSE(store.load_generation(id, 1, 1).best_scores);
}

TEST_F(Store, ANonFiniteFailureIsStoredAndReadBack) {
  Database db(dir + "/failure.db", Database::Access::write);
  RunStore store(db);
  const Lease lease = new_lease({});
  const std::int64_t id = new_run(store, lease);
  EvaluationResult failed;
  failed.fail_reason = FailReason::non_finite;
  failed.count = 7;
  failed.max_gouge = 1e-3;
  const StoredGeneration generation = one_individual(failed);
  store.write_generations(id, {&generation, 1}, std::nullopt, lease);
  const StoredGeneration back = store.load_generation(id, 0, 1);
  ASSERT_EQ(back.individuals.size(), 1u);
  ASSERT_EQ(back.individuals[0].results.size(), 1u);
  const EvaluationResult& result = back.individuals[0].results[0];
  EXPECT_EQ(result.fail_reason, FailReason::non_finite);
  EXPECT_EQ(result.count, 7);
  EXPECT_EQ(result.max_gouge, 1e-3);
}

}  // namespace
}  // namespace deburr
