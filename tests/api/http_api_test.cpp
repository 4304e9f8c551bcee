// The HTTP API served in-process on an ephemeral port, started as `deburr
// serve` starts it (start_api()) on a clock the test moves on: every read
// endpoint against the read-side views, the job endpoints' times, heartbeats
// and leases, writes with and without the token, bad requests that change
// nothing, and what a slow, greedy or odd client gets.
#include "api/http_api.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <future>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <thread>

#include "api/httplib.hpp"
#include "api/result_views.hpp"
#include "api/run_views.hpp"
#include "service/batch_queue.hpp"
#include "service/training_service.hpp"
#include "storage/job_queue.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"
#include "support/test_clock.hpp"
#include "support/test_data.hpp"

namespace deburr {
namespace {

const std::string kJob = "seed = 4\n[stop]\nmax_generations = 2\n";

// A connection of the test's own to 127.0.0.1, for what httplib's client does
// not send: a request in pieces, a body that never ends, a connection that
// sends nothing.
class RawConnection {
 public:
  explicit RawConnection(int port) : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    // One that fails shows as a send_text() that fails.
    connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address);
  }
  ~RawConnection() { close(fd_); }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  // False once the server has closed its side.
  bool send_text(const std::string& text) {
    return ::send(fd_, text.data(), text.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(text.size());
  }

  // Whether the server has sent something within `ms` milliseconds.
  bool answered_within(int ms) {
    pollfd entry{fd_, POLLIN, 0};
    return poll(&entry, 1, ms) > 0;
  }

  // What the server sends until it closes the connection; a guard of 30 s
  // keeps a server that never closes from hanging the test.
  std::string read_all() {
    std::string text;
    char buffer[4096];
    while (answered_within(30000)) {
      const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      text.append(buffer, static_cast<std::size_t>(n));
    }
    return text;
  }

  // Sends `line` every 100 ms until the server answers; the answer.
  std::string dribble_until_answered(const std::string& line) {
    for (int i = 0; i < 300 && !answered_within(100); ++i) send_text(line);
    return read_all();
  }

 private:
  int fd_;
};

// The status of an HTTP answer's first line ("HTTP/1.1 408 ..."), or -1.
int status_of(const std::string& answer) {
  std::smatch found;
  return std::regex_search(answer, found, std::regex(R"(^HTTP/1\.1 (\d{3}) )"))
             ? std::stoi(found[1])
             : -1;
}

class Api : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    path = dir + "/runs.db";
  }
  void TearDown() override {
    stop();
    TempDirTest::TearDown();
  }

  // What `deburr serve --db runs.db --token-file api.token` serves with, on
  // the test's clock; a test changes what it tests before start().
  ApiSettings settings() const {
    ApiSettings s;
    s.db_path = path;
    s.token_file = dir + "/api.token";
    s.clock = &clock;
    return s;
  }

  // Starts the server of `s` on a free port of 127.0.0.1 as `deburr serve`
  // starts it, serving on a thread of the test.
  void start(const ApiSettings& s, Writes writes = Writes::with_token) {
    started = start_api(s, "127.0.0.1", 0, writes);
    server = std::thread([this] { started.api->serve(); });
  }
  void start() { start(settings()); }

  // Stops the server and waits for serve() to end.
  void stop() {
    if (!server.joinable()) return;
    started.api->stop();
    server.join();
  }

  httplib::Client client() const { return httplib::Client("127.0.0.1", started.port); }

  std::string token() const { return started.token->token; }

  static httplib::Headers bearer(const std::string& t) {
    return {{"Authorization", "Bearer " + t}};
  }

  // GET `endpoint`: its status and JSON body.
  std::pair<int, nlohmann::json> get(const std::string& endpoint) const {
    httplib::Result r = client().Get(endpoint);
    if (!r) return {-1, nullptr};
    return {r->status, nlohmann::json::parse(r->body, nullptr, false)};
  }

  // POST `body` to `endpoint`: its status and JSON body.
  std::pair<int, nlohmann::json> post(const std::string& endpoint, const std::string& body,
                                      const httplib::Headers& headers = {}) const {
    httplib::Result r = client().Post(endpoint, headers, body, "application/toml");
    if (!r) return {-1, nullptr};
    return {r->status, nlohmann::json::parse(r->body, nullptr, false)};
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

  // Every job as `deburr jobs --json` lists it, on the server's clock.
  nlohmann::json jobs() const { return jobs_json(list_jobs(path, clock)); }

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
  StartedApi started;
  std::thread server;
};

// A copy of the results file the build trains with `deburr train
// --generations 6` and `deburr train --generations 4 --seed 2 --name second`
// (tests/CMakeLists.txt): run 1 of generations 0 to 6 and run 2, "second",
// both finished.
class ApiOfTwoRuns : public Api {
 protected:
  void SetUp() override {
    Api::SetUp();
    std::filesystem::copy_file(DEBURR_TWO_RUNS_DB, path);
  }
};

TEST_F(Api, AJobIsListedWithTheTimesOfTheServersClock) {
  start();
  clock.advance(90);
  const auto [status, made] = post("/api/jobs", kJob, bearer(token()));
  ASSERT_EQ(status, 201) << made;
  EXPECT_EQ(made["jobs"][0]["submitted_at"], "2024-01-01T00:01:30.000Z");
  clock.advance(10);
  const Lease lease = new_lease({});
  claim(lease);
  clock.advance(7.5);
  const nlohmann::json job = get("/api/jobs/1").second;
  EXPECT_EQ(job["state"], "running");
  EXPECT_EQ(job["started_at"], "2024-01-01T00:01:40.000Z");
  EXPECT_EQ(job["worker"], lease.owner);
  EXPECT_EQ(job["heartbeat_age"], 7.5);
  EXPECT_EQ(job["lease_expires_in"], 22.5);
  EXPECT_EQ(get("/api/jobs").second[0], job);
}

TEST_F(Api, ACancelEndsARunningJobAtOnceOnlyOnceItsWorkersLeaseExpired) {
  start();
  ASSERT_EQ(post("/api/jobs?seeds=1-2", kJob, bearer(token())).first, 201);
  claim(new_lease({}));
  clock.advance(20);
  claim(new_lease({}));
  clock.advance(10);  // the first job's lease expires, the second's holds
  EXPECT_EQ(post("/api/jobs/1/cancel", "", bearer(token())).second,
            nlohmann::json({{"job", 1}, {"cancelled", true}, {"state", "cancelled"}}));
  EXPECT_EQ(post("/api/jobs/2/cancel", "", bearer(token())).second,
            nlohmann::json({{"job", 2}, {"cancelled", false}, {"state", "running"}}));
  EXPECT_EQ(get("/api/jobs/2").second["cancel_requested"], true);
  EXPECT_EQ(get("/api/jobs/1").second["ended_at"], "2024-01-01T00:00:30.000Z");
}

// The query commands print these same views with --json.
TEST_F(ApiOfTwoRuns, ReadEndpointsAnswerTheViewsTheQueryCommandsPrint) {
  start();
  Database db(path, Database::Access::read);
  RunStore store(db);
  const RunInfo run = store.find_run("1");
  const nlohmann::json runs = runs_listing_json(store);
  EXPECT_EQ(get("/api/runs").second, runs);
  EXPECT_EQ(get("/api/runs/second").second, runs[1]);
  EXPECT_EQ(get("/api/runs/1").second["stale"], false);  // finished: the dashboard shows it so
  const nlohmann::json shown = generations_json(store.generations(run.id));
  auto [status, page] = get("/api/runs/1/generations");
  EXPECT_EQ(status, 200);
  EXPECT_EQ(page["generations"], shown);
  EXPECT_EQ(page["total"], 7);
  page = get("/api/runs/1/generations?offset=2&limit=3").second;
  EXPECT_EQ(page["generations"].size(), 3u);
  EXPECT_EQ(page["generations"][0], shown[2]);
  EXPECT_EQ(get("/api/runs/1/generations/3").second,
            generation_view_json(generation_view(store, run, 3)));
  EXPECT_EQ(get("/api/runs/1/best").second, best_view_json(best_view(store, run, true)));
  const nlohmann::json pass = get("/api/runs/1/best/pass").second;
  const nlohmann::json best = best_view_json(best_view(store, run, false));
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

// A run with validation and test sets: its best carries the held-out
// summary `deburr best --json` prints, and the run its validation best.
TEST_F(Api, ARunsBestCarriesItsHeldOutSummaryAndTheRunItsValidationBest) {
  Job job;
  job.validation = {{"case2", ""}};
  job.test = {{"case3", ""}};
  job.es.population = 4;
  job.stop.max_generations = 1;
  job.threads = 2;
  train(path, NewTraining{job, "", {}}, EvaluatorFactory{});
  start();
  Database db(path, Database::Access::read);
  RunStore store(db);
  const RunInfo run = store.find_run("1");
  const nlohmann::json held_out = best_view_json(best_view(store, run, false))["held_out"];
  ASSERT_TRUE(held_out.is_object());
  EXPECT_EQ(get("/api/runs/1/best").second["held_out"], held_out);
  EXPECT_EQ(get("/api/runs/1").second["validation_best"], held_out["validation"]["fitness"]);
  EXPECT_EQ(get("/api/runs").second[0]["validation_best"], held_out["validation"]["fitness"]);
}

TEST_F(ApiOfTwoRuns, UnknownIdsAndBadParametersAre4xxWithOneSentence) {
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

TEST_F(ApiOfTwoRuns, WritesNeedTheTokenAndBadOnesChangeNothing) {
  ApiSettings s = settings();
  s.max_body_bytes = 4096;
  start(s);
  const std::string job = "seed = 4\n[stop]\nmax_generations = 2\n";
  const std::string before = test::read_file(path);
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
  // A seed near 2^64 once wrapped the seed loop around until memory ran out.
  expect_error(post("/api/jobs?seeds=18446744073709551615", job, bearer(token())), 400,
               "out of range");
  expect_error(post("/api/jobs?seeds=1-3,2,2", job, bearer(token())), 400, "seed 2");
  expect_error(post("/api/jobs?optimizer=pso", job, bearer(token())), 400, "pso");
  expect_error(post("/api/jobs", std::string(5000, '#'), bearer(token())), 413, "4096 bytes");
  expect_error(post("/api/jobs/1/cancel", "", bearer(token())), 404, "no job 1");
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM jobs"), "0");
  EXPECT_EQ(test::read_file(path), before);

  auto [status, made] = post("/api/jobs?seeds=1-2&priority=3&name=api", job, bearer(token()));
  EXPECT_EQ(status, 201) << made;
  EXPECT_EQ(made["ids"], nlohmann::json({1, 2}));
  EXPECT_EQ(made["jobs"][1]["name"], "api [seed=2]");
  EXPECT_EQ(made["jobs"][1]["priority"], 3);
  EXPECT_EQ(get("/api/jobs").second, jobs());
  EXPECT_EQ(get("/api/jobs/2").second["state"], "queued");
  expect_error(post("/api/jobs/1/cancel", "", bearer("wrong")), 401, "token is wrong");
  const auto [cancelled, answer] = post("/api/jobs/1/cancel", "", bearer(token()));
  EXPECT_EQ(cancelled, 200);
  EXPECT_EQ(answer, nlohmann::json({{"job", 1}, {"cancelled", true}, {"state", "cancelled"}}));
  expect_error(post("/api/jobs/1/cancel", "", bearer(token())), 409, "job 1 is cancelled");
}

TEST_F(Api, AChunkedBodyCountsAgainstTheLargestBodyTaken) {
  ApiSettings s = settings();
  s.max_body_bytes = 4096;
  start(s);
  const std::string before = test::read_file(path);
  std::size_t sent = 0;
  // No length given: httplib sends the body chunked.
  httplib::Result r = client().Post(
      "/api/jobs", bearer(token()),
      [&sent](std::size_t, httplib::DataSink& sink) {
        const std::string chunk(1000, '#');
        if (sent < 20000) {
          sink.write(chunk.data(), chunk.size());
          sent += chunk.size();
        } else {
          sink.done();
        }
        return true;
      },
      "application/toml");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413) << r->body;
  EXPECT_NE(r->body.find("4096 bytes"), std::string::npos) << r->body;
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM jobs"), "0");
  EXPECT_EQ(test::read_file(path), before);
}

TEST_F(Api, TheTokenIsCheckedBeforeAnyOfTheBodyIsRead) {
  start();
  // A chunked body that has not ended, and a stated length of 100 MB with
  // none of it sent: both are refused for the missing token at once.
  RawConnection chunked(started.port);
  ASSERT_TRUE(
      chunked.send_text("POST /api/jobs HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n"
                        "10\r\n################\r\n"));
  const std::string answer = chunked.read_all();
  EXPECT_EQ(status_of(answer), 401) << answer;
  EXPECT_NE(answer.find("Authorization: Bearer"), std::string::npos) << answer;
  RawConnection stated(started.port);
  ASSERT_TRUE(
      stated.send_text("POST /api/jobs HTTP/1.1\r\nHost: x\r\nContent-Length: 104857600\r\n\r\n"));
  EXPECT_EQ(status_of(stated.read_all()), 401);
}

TEST_F(Api, SixteenSlowClientsDoNotKeepAnotherWaiting) {
  start();
  // Each sends a header line every 100 ms and never ends its request: under
  // a read timeout that restarts with every byte, they would hold every
  // thread for as long as they kept at it.
  std::vector<std::unique_ptr<RawConnection>> slow;
  for (int i = 0; i < 16; ++i) {
    slow.push_back(std::make_unique<RawConnection>(started.port));
    ASSERT_TRUE(slow.back()->send_text("GET /api/runs HTTP/1.1\r\n"));
  }
  std::atomic<bool> answered{false};
  std::thread dribble([&] {
    while (!answered.load()) {
      for (const auto& connection : slow) connection->send_text("X-Slow: 1\r\n");
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  httplib::Result r = client().Get("/api/runs");
  answered.store(true);
  dribble.join();
  ASSERT_TRUE(r) << "no answer while 16 slow clients were connected";
  EXPECT_EQ(r->status, 200);
}

// The deadlines are short here (0.2 s) so that the test need not wait for
// serve's default of 10 s.
TEST_F(Api, ARequestNotWholeByItsDeadlineIsAnswered408AndClosed) {
  ApiSettings s = settings();
  s.connections.request_seconds = 0.2;
  start(s);
  RawConnection slow(started.port);
  ASSERT_TRUE(slow.send_text("GET /api/runs HTTP/1.1\r\n"));
  const std::string answer = slow.dribble_until_answered("X-Slow: 1\r\n");
  EXPECT_EQ(status_of(answer), 408) << answer;
  EXPECT_NE(answer.find("within 0.2 s"), std::string::npos) << answer;
}

TEST_F(Api, ConnectionsFromOneAddressAreCapped) {
  ApiSettings s = settings();
  s.connections.max_per_address = 2;
  s.connections.request_seconds = 0.2;
  start(s);
  // Three connections that send nothing: two are taken (and time out), the
  // third is refused, whichever it is. A connection taken holds its place
  // until the client closes it, or a second after its answer.
  std::vector<std::unique_ptr<RawConnection>> idle;
  for (int i = 0; i < 3; ++i) idle.push_back(std::make_unique<RawConnection>(started.port));
  std::multiset<int> statuses;
  for (const auto& connection : idle) statuses.insert(status_of(connection->read_all()));
  EXPECT_EQ(statuses, (std::multiset<int>{408, 408, 503}));
}

// httplib compresses with brotli at its slowest setting, 20 times gzip's
// time: a few clients asking for it would take the cores.
TEST_F(ApiOfTwoRuns, AnswersAreCompressedWithGzipAtMost) {
  start();
  for (const std::string accepted : {"br", "br, gzip"}) {
    RawConnection asking(started.port);
    ASSERT_TRUE(
        asking.send_text("GET /api/runs/1/generations HTTP/1.1\r\nHost: x\r\n"
                         "Accept-Encoding: " +
                         accepted + "\r\n\r\n"));
    const std::string answer = asking.read_all();
    const std::string head = answer.substr(0, answer.find("\r\n\r\n"));
    EXPECT_EQ(status_of(answer), 200) << head;
    EXPECT_EQ(head.find("Content-Encoding: br"), std::string::npos) << head;
    EXPECT_EQ(head.find("Content-Encoding: gzip") != std::string::npos,
              accepted.find("gzip") != std::string::npos)
        << head;
  }
}

// One job whose stored JSON is malformed made GET /api/jobs answer 500.
TEST_F(Api, AJobWhoseStoredJsonIsMalformedIsListedWithItsReason) {
  start();
  ASSERT_EQ(post("/api/jobs?seeds=1-2", "[stop]\nmax_generations = 3\n", bearer(token())).first,
            201);
  test::sql_exec(path, "UPDATE jobs SET job_resolved = '{\"name\": ' WHERE id = 2");
  const auto [status, listed] = get("/api/jobs");
  EXPECT_EQ(status, 200) << listed;
  EXPECT_EQ(listed, jobs());
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[1]["reason"], "the queued job is not valid: it is not JSON");
  EXPECT_EQ(get("/api/jobs/2").second, listed[1]);
}

// httplib built a part for each byte range a request asked for: 16 clients
// asking for a thousand ranges each took 2 GB. An answer is always whole.
TEST_F(ApiOfTwoRuns, ARequestForByteRangesGetsTheWholeAnswer) {
  start();
  std::string ranges = "bytes=0-0";
  for (int i = 1; i < 1000; ++i) ranges += ",0-" + std::to_string(i);
  httplib::Result whole = client().Get("/api/runs");
  httplib::Result ranged = client().Get("/api/runs", {{"Range", ranges}});
  ASSERT_TRUE(whole && ranged);
  EXPECT_EQ(ranged->status, 200);
  EXPECT_EQ(ranged->body, whole->body);
}

// A misspelt parameter (seed=7 for seeds=7) queued seed 1 without a word,
// and of a parameter given twice the first counted.
TEST_F(ApiOfTwoRuns, AParameterAnEndpointDoesNotTakeOrTakesOnceIsRefused) {
  start();
  const std::string job = "[stop]\nmax_generations = 1\n";
  expect_error(post("/api/jobs?seed=7", job, bearer(token())), 400,
               "takes no parameter 'seed' (it takes name, priority, seeds, optimizer)");
  expect_error(post("/api/jobs?seeds=1&seeds=2", job, bearer(token())), 400,
               "'seeds' is given more than once");
  expect_error(get("/api/runs?limit=5"), 400, "takes no parameter 'limit' (it takes none)");
  expect_error(get("/api/runs/1/best/pass?case=0&case=5"), 400, "'case' is given more than once");
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM jobs"), "0");
  EXPECT_EQ(get("/api/runs/1/generations?offset=1&limit=2").first, 200);
}

// A body of comments and blank lines (or a byte order mark alone) queued
// the default job of 100 generations.
TEST_F(Api, AJobFileThatSetsNothingIsRefused) {
  start();
  for (const std::string body : {"# nothing yet\n\n", "\xEF\xBB\xBF", "  \n\t\n"}) {
    expect_error(post("/api/jobs", body, bearer(token())), 400, "the job file sets nothing");
  }
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM jobs"), "0");
  EXPECT_EQ(post("/api/jobs", "# a comment\nseed = 2\n", bearer(token())).first, 201);
}

// "bearer" was refused as a wrong token, though an authentication scheme's
// name is case-insensitive; Basic credentials were called a wrong token.
TEST_F(Api, TheBearerSchemeIsCaseInsensitiveAndOthersAreNamed) {
  start();
  const std::string job = "seed = 3\n";
  EXPECT_EQ(post("/api/jobs", job, {{"Authorization", "bearer " + token()}}).first, 201);
  expect_error(post("/api/jobs", job, {{"Authorization", "Basic dXNlcjpwYXNz"}}), 401,
               "takes a bearer token ('Authorization: Bearer TOKEN'), not Basic credentials");
}

// HTTP/1.1 requires a Host header, and a server must refuse a request
// without one (RFC 9112, section 3.2).
TEST_F(Api, ARequestWithoutAHostIsRefused) {
  start();
  RawConnection bare(started.port);
  ASSERT_TRUE(bare.send_text("GET /api/runs HTTP/1.1\r\n\r\n"));
  const std::string answer = bare.read_all();
  EXPECT_EQ(status_of(answer), 400) << answer;
  EXPECT_NE(answer.find("needs a Host header"), std::string::npos) << answer;
}

// serve migrated an older results file at start-up; the first submission
// migrates it now.
TEST_F(Api, AnOlderResultsFileIsServedAsItIs) {
  const std::string old = dir + "/old.db";
  std::filesystem::copy_file(test::data_path("schema2.db"), old);
  const std::string before = test::read_file(old);
  ApiSettings s = settings();
  s.db_path = old;
  start(s);
  EXPECT_EQ(get("/api/runs").first, 200);
  stop();
  EXPECT_EQ(test::read_file(old), before);
}

// A stop asked for before serve() had begun was lost (httplib stops only a
// server whose accept loop runs): a SIGTERM as `deburr serve` started left it
// serving for ever.
TEST_F(Api, AStopBeforeServingBeginsIsHeard) {
  started = start_api(settings(), "127.0.0.1", 0, Writes::with_token);
  started.api->stop();
  std::future<void> serving = std::async(std::launch::async, [this] { started.api->serve(); });
  const bool ended = serving.wait_for(std::chrono::seconds(30)) == std::future_status::ready;
  EXPECT_TRUE(ended) << "serve() went on serving after a stop";
  if (!ended) started.api->stop();  // it serves by now, and so hears this one
}

TEST_F(Api, WithoutATokenWritesAreRefused) {
  start(settings(), Writes::refused);
  expect_error(post("/api/jobs", "seed = 1\n", bearer("x")), 403, "--no-token");
}

}  // namespace
}  // namespace deburr
