// RunStore: the lease on a run, results that round-trip, and generations
// stored in groups.
#include "storage/run_store.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "support/generations.hpp"
#include "support/run_command.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"

namespace deburr {
namespace {

class Store : public test::TempDirTest {};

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

// Lease terms other processes can outlive in a test: 0.2 s without a renewal.
const LeaseTerms kShortLease{0.05, 0.2};

TEST_F(Store, ARunIsHeldByItsLeaseUntilItEnds) {
  Database db(dir + "/owner.db", Database::Access::write);
  RunStore store(db);
  const Lease lease = new_lease({});
  const std::int64_t id = new_run(store, lease);
  RunInfo run = store.find_run(std::to_string(id));
  EXPECT_EQ(run.lease_owner, lease.owner);
  EXPECT_TRUE(run.lease_held());
  EXPECT_NEAR(*run.lease_left, 30, 1);
  EXPECT_NEAR(*run.heartbeat_age, 0, 1);
  store.set_status(id, RunStatus::interrupted, "interrupted", lease);
  run = store.find_run(std::to_string(id));
  EXPECT_EQ(run.lease_owner, "");
  EXPECT_FALSE(run.lease_held());
  EXPECT_FALSE(run.pid);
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

TEST_F(Store, ALiveLeaseRefusesAClaimAndAnExpiredOneIsTakenOver) {
  Database db(dir + "/lease.db", Database::Access::write);
  RunStore store(db);
  const Lease first = new_lease(kShortLease);
  const std::int64_t id = new_run(store, first);
  const Lease second = new_lease(kShortLease);
  try {
    store.claim(id, 1, second, [](const RunInfo&) {});
    ADD_FAILURE() << "a claim of a held run passed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is being trained by " + first.owner), std::string::npos)
        << e.what();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_FALSE(store.find_run(std::to_string(id)).lease_held());
  EXPECT_FALSE(store.renew(id, first).held);  // an expired lease is never renewed
  store.claim(id, 1, second, [](const RunInfo&) {});
  EXPECT_EQ(store.find_run(std::to_string(id)).lease_owner, second.owner);
}

// Fencing: a holder whose lease expired writes nothing, even before another
// takes the run over, and its status change is refused too.
TEST_F(Store, AHolderPastItsLeaseCannotWrite) {
  Database db(dir + "/fence.db", Database::Access::write);
  RunStore store(db);
  const Lease lease = new_lease(kShortLease);
  const std::int64_t id = new_run(store, lease);
  StoredGeneration generation = one_individual(EvaluationResult{});
  store.write_generations(id, {&generation, 1}, std::nullopt, lease);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ++generation.gen;
  EXPECT_THROW(store.write_generations(id, {&generation, 1}, std::nullopt, lease), LeaseLost);
  EXPECT_THROW(store.set_store_seconds(id, {0, 0, 1.0}, lease), LeaseLost);
  EXPECT_THROW(store.set_status(id, RunStatus::finished, "max_generations", lease), LeaseLost);
  EXPECT_EQ(store.generations(id).size(), 1u);
  EXPECT_EQ(store.find_run(std::to_string(id)).status, RunStatus::running);
  EXPECT_FALSE(store.generations(id)[0].store_seconds);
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
