// The HTTP API served in-process on an ephemeral port, on a clock the test
// moves on: the job endpoints' times, heartbeats and leases, and a cancel
// that ends a job at once only once its worker's lease has expired.
#include "api/http_api.hpp"

#include <gtest/gtest.h>

#include <future>
#include <nlohmann/json.hpp>
#include <thread>

#include "api/httplib.hpp"
#include "storage/job_queue.hpp"
#include "support/temp_dir_test.hpp"
#include "support/test_clock.hpp"

namespace deburr {
namespace {

const std::string kToken(64, 'k');
const std::string kJob = "seed = 4\n[stop]\nmax_generations = 2\n";

class Api : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    path = dir + "/runs.db";
    ApiSettings settings;
    settings.db_path = path;
    settings.token = kToken;
    settings.clock = &clock;
    api.emplace(settings);
    port = api->bind("127.0.0.1", 0);
    server = std::thread([this] { api->serve(); });
    // Answered once serve() runs: stop() can stop it from then on.
    ASSERT_TRUE(client().Get("/api/jobs"));
  }
  void TearDown() override {
    api->stop();
    server.join();
    TempDirTest::TearDown();
  }

  httplib::Client client() const { return httplib::Client("127.0.0.1", port); }

  // The status and JSON body of a POST with the token.
  std::pair<int, nlohmann::json> post(const std::string& endpoint, const std::string& body) {
    httplib::Result r =
        client().Post(endpoint, {{"Authorization", "Bearer " + kToken}}, body, "application/toml");
    if (!r) return {-1, nullptr};
    return {r->status, nlohmann::json::parse(r->body, nullptr, false)};
  }

  nlohmann::json get(const std::string& endpoint) {
    httplib::Result r = client().Get(endpoint);
    return r ? nlohmann::json::parse(r->body, nullptr, false) : nullptr;
  }

  // Claims the next job for a worker of `lease`, as a worker's claim would.
  void claim(const Lease& lease) {
    Database db(path, Database::Access::update);
    JobQueue(db, clock).claim_next(
        lease, std::nullopt,
        [](const std::string& name, const std::string& resolved, const std::string& given) {
          return NewRun{name, "es", "line", 1, given, resolved, {"case1"}, "t", 1};
        });
  }

  test::TestClock clock;
  std::string path;
  std::optional<HttpApi> api;
  int port = 0;
  std::thread server;
};

TEST_F(Api, AJobIsListedWithTheTimesOfTheServersClock) {
  clock.advance(90);
  const auto [status, made] = post("/api/jobs", kJob);
  ASSERT_EQ(status, 201) << made;
  EXPECT_EQ(made["jobs"][0]["submitted_at"], "2024-01-01T00:01:30.000Z");
  clock.advance(10);
  const Lease lease = new_lease({});
  claim(lease);
  clock.advance(7.5);
  const nlohmann::json job = get("/api/jobs/1");
  EXPECT_EQ(job["state"], "running");
  EXPECT_EQ(job["started_at"], "2024-01-01T00:01:40.000Z");
  EXPECT_EQ(job["worker"], lease.owner);
  EXPECT_EQ(job["heartbeat_age"], 7.5);
  EXPECT_EQ(job["lease_expires_in"], 22.5);
  EXPECT_EQ(get("/api/jobs")[0], job);
}

TEST_F(Api, ACancelEndsARunningJobAtOnceOnlyOnceItsWorkersLeaseExpired) {
  ASSERT_EQ(post("/api/jobs?seeds=1-2", kJob).first, 201);
  claim(new_lease({}));
  clock.advance(20);
  claim(new_lease({}));
  clock.advance(10);  // the first job's lease expires, the second's holds
  EXPECT_EQ(post("/api/jobs/1/cancel", "").second,
            nlohmann::json({{"job", 1}, {"cancelled", true}, {"state", "cancelled"}}));
  EXPECT_EQ(post("/api/jobs/2/cancel", "").second,
            nlohmann::json({{"job", 2}, {"cancelled", false}, {"state", "running"}}));
  EXPECT_EQ(get("/api/jobs/2")["cancel_requested"], true);
  EXPECT_EQ(get("/api/jobs/1")["ended_at"], "2024-01-01T00:00:30.000Z");
}

// A stop asked for before serve() had begun was lost (httplib stops only a
// server whose accept loop runs): a SIGTERM as `deburr serve` started left it
// serving for ever.
TEST_F(Api, AStopBeforeServingBeginsIsHeard) {
  ApiSettings settings;
  settings.db_path = path;
  HttpApi idle(settings);
  idle.bind("127.0.0.1", 0);
  idle.stop();
  std::future<void> serving = std::async(std::launch::async, [&idle] { idle.serve(); });
  const bool ended = serving.wait_for(std::chrono::seconds(30)) == std::future_status::ready;
  EXPECT_TRUE(ended) << "serve() went on serving after a stop";
  if (!ended) idle.stop();  // it serves by now, and so hears this one
}

}  // namespace
}  // namespace deburr
