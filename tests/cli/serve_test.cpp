// deburr serve from outside: every endpoint over HTTP, with and without the
// token, bad requests that change nothing, and readers beside a worker.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "support/run_command.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"

// Last: it includes <resolv.h>, whose macro _res breaks other headers.
#include <httplib.h>

namespace deburr {
namespace {

using test::run_deburr;

class Serve : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    ASSERT_EQ(run_deburr({"train", "--db", db(), "--generations", "6", "--quiet"}).status, 0);
    ASSERT_EQ(run_deburr({"train", "--db", db(), "--generations", "4", "--seed", "2", "--name",
                          "second", "--quiet"})
                  .status,
              0);
  }

  void TearDown() override {
    if (server_.pid > 0) {
      kill(server_.pid, SIGTERM);
      const test::CommandResult r = test::wait_deburr(server_);
      EXPECT_EQ(r.status, 0) << r.err;
    }
    TempDirTest::TearDown();
  }

  std::string db() const { return dir + "/runs.db"; }
  std::string token_file() const { return dir + "/api.token"; }

  // Starts the server on a free port; returns what it printed first.
  std::string start(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"serve",       "--db",         db(),        "--listen",
                                     "127.0.0.1:0", "--token-file", token_file()};
    args.insert(args.end(), extra.begin(), extra.end());
    server_ = test::start_deburr(args);
    const std::regex url(R"(http://127\.0\.0\.1:(\d+)/)");
    for (int i = 0; i < 400; ++i) {
      const std::string out = test::read_file(server_.dir + "/out");
      std::smatch found;
      if (std::regex_search(out, found, url) &&
          out.find('\n', found.position()) != std::string::npos) {
        port_ = std::stoi(found[1]);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        return test::read_file(server_.dir + "/out");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "the server printed no address: " << test::read_file(server_.dir + "/err");
    return {};
  }

  httplib::Client client() const { return httplib::Client("127.0.0.1", port_); }

  std::string token() const {
    std::string t = test::read_file(token_file());
    while (!t.empty() && t.back() == '\n') t.pop_back();
    return t;
  }

  httplib::Headers bearer(const std::string& t) const { return {{"Authorization", "Bearer " + t}}; }

  // GET `path`: its status and JSON body.
  std::pair<int, nlohmann::json> get(const std::string& path) const {
    httplib::Result r = client().Get(path);
    if (!r) return {-1, nullptr};
    return {r->status, nlohmann::json::parse(r->body, nullptr, false)};
  }

  std::pair<int, nlohmann::json> post(const std::string& path, const std::string& body,
                                      const httplib::Headers& headers = {}) const {
    httplib::Result r = client().Post(path, headers, body, "application/toml");
    if (!r) return {-1, nullptr};
    return {r->status, nlohmann::json::parse(r->body, nullptr, false)};
  }

  nlohmann::json cli_json(const std::vector<std::string>& args) const {
    const test::CommandResult r = run_deburr(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out);
  }

  // The error of a failed request: one sentence, no line break.
  static void expect_error(const std::pair<int, nlohmann::json>& answer, int status,
                           const std::string& mention) {
    EXPECT_EQ(answer.first, status) << answer.second;
    ASSERT_TRUE(answer.second.is_object() && answer.second.contains("error")) << answer.second;
    const std::string error = answer.second["error"];
    EXPECT_NE(error.find(mention), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }

  test::Background server_;
  int port_ = 0;
};

TEST_F(Serve, TheTokenIsMadeOnceWithMode0600AndShownOnlyThen) {
  const std::string first = start();
  struct stat info {};
  ASSERT_EQ(stat(token_file().c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
  EXPECT_EQ(token().size(), 64u);
  EXPECT_NE(first.find(token()), std::string::npos) << first;
  kill(server_.pid, SIGTERM);
  EXPECT_EQ(test::wait_deburr(server_).status, 0);
  const std::string again = start();
  EXPECT_EQ(again.find(token()), std::string::npos) << again;
  EXPECT_NE(again.find("need the token in " + token_file()), std::string::npos) << again;
}

TEST_F(Serve, ReadEndpointsAnswerAsTheQueryCommandsPrint) {
  start();
  EXPECT_EQ(get("/api/runs").second, cli_json({"runs", "--db", db(), "--json"}));
  EXPECT_EQ(get("/api/runs/second").second, cli_json({"runs", "--db", db(), "--json"})[1]);
  const nlohmann::json shown = cli_json({"show", "1", "--db", db(), "--json"});
  auto [status, page] = get("/api/runs/1/generations");
  EXPECT_EQ(status, 200);
  EXPECT_EQ(page["generations"], shown["generations"]);
  EXPECT_EQ(page["total"], 7);
  page = get("/api/runs/1/generations?offset=2&limit=3").second;
  EXPECT_EQ(page["generations"].size(), 3u);
  EXPECT_EQ(page["generations"][0], shown["generations"][2]);
  EXPECT_EQ(get("/api/runs/1/generations/3").second,
            cli_json({"show", "1", "--gen", "3", "--db", db(), "--json"}));
  EXPECT_EQ(get("/api/runs/1/best").second,
            cli_json({"best", "1", "--rules", "--db", db(), "--json"}));
  const nlohmann::json pass = get("/api/runs/1/best/pass").second;
  const nlohmann::json best = cli_json({"best", "1", "--db", db(), "--json"});
  EXPECT_EQ(pass["result"]["score"], best["results"][0]["score"]);  // the pass that was scored
  EXPECT_EQ(pass["surface"]["x2"].size(), pass["surface"]["final"].size());
  EXPECT_GT(pass["trace"]["t"].size(), 10u);
  EXPECT_EQ(pass["trace"]["t"].size(), pass["trace"]["F1"].size());
  EXPECT_EQ(get("/api/jobs").second, nlohmann::json::array());
  httplib::Result page_html = client().Get("/");
  ASSERT_TRUE(page_html);
  EXPECT_EQ(page_html->status, 200);
  EXPECT_NE(page_html->get_header_value("Content-Type").find("text/html"), std::string::npos);
  httplib::Result library = client().Get("/lib/dygraph.min.js");
  ASSERT_TRUE(library);
  EXPECT_EQ(library->status, 200);
  EXPECT_EQ(library->body, test::read_file("/usr/share/javascript/dygraphs/dygraph.min.js"));
}

TEST_F(Serve, UnknownIdsAndBadParametersAre4xxWithOneSentence) {
  start();
  expect_error(get("/api/runs/99"), 404, "no run");
  expect_error(get("/api/runs/1/generations/999"), 404, "has no generation 999");
  expect_error(get("/api/runs/1/generations/x"), 400, "not a whole number");
  expect_error(get("/api/runs/1/generations?limit=0"), 400, "limit");
  expect_error(get("/api/runs/1/generations?offset=-1"), 400, "offset");
  expect_error(get("/api/runs/1/best/pass?case=3"), 400, "has no case 3");
  expect_error(get("/api/jobs/7"), 404, "no job 7");
  expect_error(get("/api/nothing"), 404, "there is no GET /api/nothing");
}

TEST_F(Serve, WritesNeedTheTokenAndBadOnesChangeNothing) {
  start({"--max-body", "4096"});
  const std::string job = "seed = 4\n[stop]\nmax_generations = 2\n";
  const std::string before = test::read_file(db());
  expect_error(post("/api/jobs", job), 401, "Authorization: Bearer");
  expect_error(post("/api/jobs", job, bearer("wrong")), 401, "token is wrong");
  expect_error(post("/api/jobs", "seed = \n", bearer(token())), 400, "the job file:1");
  expect_error(post("/api/jobs", "[es]\npopulation = 0\n", bearer(token())), 400, "es.population");
  expect_error(post("/api/jobs", "", bearer(token())), 400, "body is empty");
  // Over HTTP a job names built-in cases only: no file of the host is read.
  const auto profile = post("/api/jobs", "cases = [\"/etc/passwd\"]\n", bearer(token()));
  expect_error(profile, 400, "profile files are not read");
  EXPECT_EQ(profile.second.dump().find("root:"), std::string::npos) << profile.second;
  expect_error(post("/api/jobs?priority=high", job, bearer(token())), 400, "priority");
  expect_error(post("/api/jobs?seeds=9-1", job, bearer(token())), 400, "--seeds");
  expect_error(post("/api/jobs", std::string(5000, '#'), bearer(token())), 413, "4096 bytes");
  expect_error(post("/api/jobs/1/cancel", "", bearer(token())), 404, "no job 1");
  EXPECT_EQ(test::sql_value(db(), "SELECT count(*) FROM jobs"), "0");
  EXPECT_EQ(test::read_file(db()), before);

  auto [status, made] = post("/api/jobs?seeds=1-2&priority=3&name=api", job, bearer(token()));
  EXPECT_EQ(status, 201) << made;
  EXPECT_EQ(made["ids"], nlohmann::json({1, 2}));
  EXPECT_EQ(made["jobs"][1]["name"], "api [seed=2]");
  EXPECT_EQ(made["jobs"][1]["priority"], 3);
  EXPECT_EQ(get("/api/jobs").second, cli_json({"jobs", "--db", db(), "--json"}));
  EXPECT_EQ(get("/api/jobs/2").second["state"], "queued");
  expect_error(post("/api/jobs/1/cancel", "", bearer("wrong")), 401, "token is wrong");
  const auto [cancelled, answer] = post("/api/jobs/1/cancel", "", bearer(token()));
  EXPECT_EQ(cancelled, 200);
  EXPECT_EQ(answer, nlohmann::json({{"job", 1}, {"cancelled", true}, {"state", "cancelled"}}));
  expect_error(post("/api/jobs/1/cancel", "", bearer(token())), 409, "job 1 is cancelled");
}

TEST_F(Serve, WithoutATokenWritesAreRefusedAndOnlyLoopbackIsServed) {
  start({"--no-token"});
  expect_error(post("/api/jobs", "seed = 1\n", bearer("x")), 403, "--no-token");
  const test::CommandResult wide =
      run_deburr({"serve", "--db", db(), "--listen", "0.0.0.0:0", "--no-token"});
  EXPECT_EQ(wide.status, 2);
  EXPECT_NE(wide.err.find("for a loopback address only"), std::string::npos) << wide.err;
  const test::CommandResult bad = run_deburr({"serve", "--db", db(), "--listen", "8080"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("is not an address"), std::string::npos) << bad.err;
}

TEST_F(Serve, ATokenFileOthersMayReadIsRefused) {
  test::write_file(token_file(), "secret\n");
  chmod(token_file().c_str(), 0644);
  const test::CommandResult r =
      run_deburr({"serve", "--db", db(), "--listen", "127.0.0.1:0", "--token-file", token_file()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("chmod 600"), std::string::npos) << r.err;
}

// Readers polling every endpoint while a worker trains and commits beside
// them: every answer is 200, none says "locked".
TEST_F(Serve, ManyReadersBesideAWorkerSeeNoLockedDatabase) {
  start();
  ASSERT_EQ(post("/api/jobs?seeds=1-2", "[es]\npopulation = 30\n[stop]\nmax_generations = 40\n",
                 bearer(token()))
                .first,
            201);
  test::Background worker =
      test::start_deburr({"worker", "--db", db(), "--once", "--threads", "1", "--heartbeat", "0.05",
                          "--lease-timeout", "2", "--quiet"});
  std::atomic<bool> done{false};
  std::atomic<int> answers{0}, failures{0};
  std::string failure;
  std::mutex failure_mutex;
  std::vector<std::thread> readers;
  for (int r = 0; r < 6; ++r) {
    readers.emplace_back([&, r] {
      httplib::Client c("127.0.0.1", port_);
      const std::vector<std::string> paths = {"/api/runs", "/api/jobs", "/api/runs/3/generations",
                                              "/api/runs/1/best", "/api/jobs/1"};
      for (int i = 0; !done.load(); ++i) {
        const std::string& path = paths[(i + r) % paths.size()];
        httplib::Result res = c.Get(path);
        ++answers;
        // Run 3 exists once the worker claims the first job.
        const bool fine = res && (res->status == 200 ||
                                  (res->status == 404 && path.find("/3/") != std::string::npos));
        if (!fine || (res && res->body.find("locked") != std::string::npos)) {
          ++failures;
          std::lock_guard lock(failure_mutex);
          failure =
              path + ": " + (res ? std::to_string(res->status) + " " + res->body : "no answer");
        }
      }
    });
  }
  const test::CommandResult worked = test::wait_deburr(worker);
  done.store(true);
  for (std::thread& t : readers) t.join();
  EXPECT_EQ(worked.status, 0) << worked.err;
  EXPECT_EQ(failures.load(), 0) << failure;
  EXPECT_GT(answers.load(), 100);
  EXPECT_EQ(test::sql_value(db(), "SELECT count(*) FROM jobs WHERE state = 'finished'"), "2");
}

}  // namespace
}  // namespace deburr
