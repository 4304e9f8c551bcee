// deburr serve from outside: every endpoint over HTTP, with and without the
// token, bad requests that change nothing, and readers beside a worker.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <thread>

#include "api/httplib.hpp"
#include "support/run_command.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"
#include "support/test_data.hpp"

namespace deburr {
namespace {

using test::run_deburr;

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
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
  }
  ~RawConnection() { close(fd_); }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  bool connected() const { return connected_; }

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
  bool connected_ = false;
};

// The status of an HTTP answer's first line ("HTTP/1.1 408 ..."), or -1.
int status_of(const std::string& answer) {
  std::smatch found;
  return std::regex_search(answer, found, std::regex(R"(^HTTP/1\.1 (\d{3}) )"))
             ? std::stoi(found[1])
             : -1;
}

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
  std::string start(std::vector<std::string> extra = {}) { return start_on(db(), extra); }

  // The same, serving the results file `database`.
  std::string start_on(const std::string& database, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"serve",       "--db",         database,    "--listen",
                                     "127.0.0.1:0", "--token-file", token_file()};
    args.insert(args.end(), extra.begin(), extra.end());
    server_ = test::start_deburr(args);
    const std::regex url(R"(http://127\.0\.0\.1:(\d+)/)");
    for (int i = 0; i < 400; ++i) {
      const std::string out = test::read_file(server_.dir + "/out");
      std::smatch found;
      if (std::regex_search(out, found, url) &&
          out.find('\n', found.position()) != std::string::npos) {
        port_ = std::stoi(found[1]);  // printed once it listens, with the lines before it
        return out;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "the server printed no address: " << test::read_file(server_.dir + "/err");
    return {};
  }

  // Runs a serve that must refuse to start: if it serves instead, it is
  // stopped (and the test fails on its status) rather than left running.
  static test::CommandResult refused_serve(const std::vector<std::string>& args) {
    test::Background server = test::start_deburr(args);
    if (!test::wait_for_output(server, "error", 1)) kill(server.pid, SIGTERM);
    return test::wait_deburr(server);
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
  EXPECT_EQ(get("/api/runs/1").second["stale"], false);  // finished: the dashboard shows it so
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
  // A seed near 2^64 once wrapped the seed loop around until memory ran out.
  expect_error(post("/api/jobs?seeds=18446744073709551615", job, bearer(token())), 400,
               "out of range");
  expect_error(post("/api/jobs?seeds=1-3,2,2", job, bearer(token())), 400, "seed 2");
  expect_error(post("/api/jobs?optimizer=pso", job, bearer(token())), 400, "pso");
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

TEST_F(Serve, AChunkedBodyCountsAgainstTheLargestBodyTaken) {
  start({"--max-body", "4096"});
  const std::string before = test::read_file(db());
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
  EXPECT_EQ(test::sql_value(db(), "SELECT count(*) FROM jobs"), "0");
  EXPECT_EQ(test::read_file(db()), before);
}

TEST_F(Serve, TheTokenIsCheckedBeforeAnyOfTheBodyIsRead) {
  start();
  // A chunked body that has not ended, and a stated length of 100 MB with
  // none of it sent: both are refused for the missing token at once.
  RawConnection chunked(port_);
  ASSERT_TRUE(
      chunked.send_text("POST /api/jobs HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n"
                        "10\r\n################\r\n"));
  const std::string answer = chunked.read_all();
  EXPECT_EQ(status_of(answer), 401) << answer;
  EXPECT_NE(answer.find("Authorization: Bearer"), std::string::npos) << answer;
  RawConnection stated(port_);
  ASSERT_TRUE(
      stated.send_text("POST /api/jobs HTTP/1.1\r\nHost: x\r\nContent-Length: 104857600\r\n\r\n"));
  EXPECT_EQ(status_of(stated.read_all()), 401);
}

TEST_F(Serve, SixteenSlowClientsDoNotKeepAnotherWaiting) {
  start();
  // Each sends a header line every 100 ms and never ends its request: under
  // a read timeout that restarts with every byte, they would hold every
  // thread for as long as they kept at it.
  std::vector<std::unique_ptr<RawConnection>> slow;
  for (int i = 0; i < 16; ++i) {
    slow.push_back(std::make_unique<RawConnection>(port_));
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

TEST_F(Serve, ARequestNotWholeByItsDeadlineIsAnswered408AndClosed) {
  start({"--request-timeout", "1"});
  RawConnection slow(port_);
  ASSERT_TRUE(slow.send_text("GET /api/runs HTTP/1.1\r\n"));
  const std::string answer = slow.dribble_until_answered("X-Slow: 1\r\n");
  EXPECT_EQ(status_of(answer), 408) << answer;
  EXPECT_NE(answer.find("within 1 s"), std::string::npos) << answer;
}

TEST_F(Serve, ConnectionsFromOneAddressAreCapped) {
  start({"--max-per-address", "2", "--request-timeout", "1"});
  // Three connections that send nothing: two are taken (and time out), the
  // third is refused, whichever it is.
  std::vector<std::unique_ptr<RawConnection>> idle;
  for (int i = 0; i < 3; ++i) idle.push_back(std::make_unique<RawConnection>(port_));
  std::multiset<int> statuses;
  for (const auto& connection : idle) statuses.insert(status_of(connection->read_all()));
  EXPECT_EQ(statuses, (std::multiset<int>{408, 408, 503}));
}

// httplib compresses with brotli at its slowest setting, 20 times gzip's
// time: a few clients asking for it would take the cores.
TEST_F(Serve, AnswersAreCompressedWithGzipAtMost) {
  start();
  for (const std::string accepted : {"br", "br, gzip"}) {
    RawConnection asking(port_);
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
TEST_F(Serve, AJobWhoseStoredJsonIsMalformedIsListedWithItsReason) {
  test::write_file(dir + "/job.toml", "[stop]\nmax_generations = 3\n");
  ASSERT_EQ(run_deburr({"submit", dir + "/job.toml", "--seeds", "1-2", "--db", db()}).status, 0);
  test::sql_exec(db(), "UPDATE jobs SET job_resolved = '{\"name\": ' WHERE id = 2");
  start();
  const auto [status, jobs] = get("/api/jobs");
  EXPECT_EQ(status, 200) << jobs;
  EXPECT_EQ(jobs, cli_json({"jobs", "--db", db(), "--json"}));
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[1]["reason"], "the queued job is not valid: it is not JSON");
  EXPECT_EQ(get("/api/jobs/2").second, jobs[1]);
}

// httplib built a part for each byte range a request asked for: 16 clients
// asking for a thousand ranges each took 2 GB. An answer is always whole.
TEST_F(Serve, ARequestForByteRangesGetsTheWholeAnswer) {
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
TEST_F(Serve, AParameterAnEndpointDoesNotTakeOrTakesOnceIsRefused) {
  start();
  const std::string job = "[stop]\nmax_generations = 1\n";
  expect_error(post("/api/jobs?seed=7", job, bearer(token())), 400,
               "takes no parameter 'seed' (it takes name, priority, seeds, optimizer)");
  expect_error(post("/api/jobs?seeds=1&seeds=2", job, bearer(token())), 400,
               "'seeds' is given more than once");
  expect_error(get("/api/runs?limit=5"), 400, "takes no parameter 'limit' (it takes none)");
  expect_error(get("/api/runs/1/best/pass?case=0&case=5"), 400, "'case' is given more than once");
  EXPECT_EQ(test::sql_value(db(), "SELECT count(*) FROM jobs"), "0");
  EXPECT_EQ(get("/api/runs/1/generations?offset=1&limit=2").first, 200);
}

// A body of comments and blank lines (or a byte order mark alone) queued
// the default job of 100 generations.
TEST_F(Serve, AJobFileThatSetsNothingIsRefused) {
  start();
  for (const std::string body : {"# nothing yet\n\n", "\xEF\xBB\xBF", "  \n\t\n"}) {
    expect_error(post("/api/jobs", body, bearer(token())), 400, "the job file sets nothing");
  }
  EXPECT_EQ(test::sql_value(db(), "SELECT count(*) FROM jobs"), "0");
  EXPECT_EQ(post("/api/jobs", "# a comment\nseed = 2\n", bearer(token())).first, 201);
}

// "bearer" was refused as a wrong token, though an authentication scheme's
// name is case-insensitive; Basic credentials were called a wrong token.
TEST_F(Serve, TheBearerSchemeIsCaseInsensitiveAndOthersAreNamed) {
  start();
  const std::string job = "seed = 3\n";
  EXPECT_EQ(post("/api/jobs", job, {{"Authorization", "bearer " + token()}}).first, 201);
  expect_error(post("/api/jobs", job, {{"Authorization", "Basic dXNlcjpwYXNz"}}), 401,
               "takes a bearer token ('Authorization: Bearer TOKEN'), not Basic credentials");
}

// HTTP/1.1 requires a Host header, and a server must refuse a request
// without one (RFC 9112, section 3.2).
TEST_F(Serve, ARequestWithoutAHostIsRefused) {
  start();
  RawConnection bare(port_);
  ASSERT_TRUE(bare.send_text("GET /api/runs HTTP/1.1\r\n\r\n"));
  const std::string answer = bare.read_all();
  EXPECT_EQ(status_of(answer), 400) << answer;
  EXPECT_NE(answer.find("needs a Host header"), std::string::npos) << answer;
}

TEST_F(Serve, AServerThatCannotStartMakesNoFile) {
  const std::string other = dir + "/other.db", other_token = dir + "/other.token";
  // A port another program listens on (without SO_REUSEPORT).
  const int holder = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  ASSERT_EQ(bind(holder, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(listen(holder, 1), 0);
  ASSERT_EQ(getsockname(holder, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const std::string taken = "127.0.0.1:" + std::to_string(ntohs(address.sin_port));
  const test::CommandResult on_taken =
      run_deburr({"serve", "--db", other, "--listen", taken, "--token-file", other_token});
  close(holder);
  EXPECT_EQ(on_taken.status, 2);
  EXPECT_NE(on_taken.err.find("the port is taken"), std::string::npos) << on_taken.err;
  const test::CommandResult no_folder = run_deburr(
      {"serve", "--db", other, "--listen", "127.0.0.1:0", "--token-file", dir + "/none/t"});
  EXPECT_EQ(no_folder.status, 2);
  EXPECT_NE(no_folder.err.find("token file"), std::string::npos) << no_folder.err;
  EXPECT_FALSE(std::filesystem::exists(other));
  EXPECT_FALSE(std::filesystem::exists(other_token));
}

TEST_F(Serve, ASecondServerOnTheSamePortFailsToStart) {
  start();
  const std::string other = dir + "/other.db";
  const test::CommandResult r =
      refused_serve({"serve", "--db", other, "--listen", "127.0.0.1:" + std::to_string(port_),
                     "--token-file", dir + "/other.token"});
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.err.find("the port is taken"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(other));
}

TEST_F(Serve, AnOlderResultsFileIsServedAsItIs) {
  const std::string old = dir + "/old.db";
  std::filesystem::copy_file(test::data_path("schema2.db"), old);
  const std::string before = test::read_file(old);
  start_on(old);
  EXPECT_EQ(get("/api/runs").first, 200);
  kill(server_.pid, SIGTERM);
  EXPECT_EQ(test::wait_deburr(server_).status, 0);
  server_.pid = -1;
  EXPECT_EQ(test::read_file(old), before);
}

TEST_F(Serve, AWeakTokenIsRefused) {
  test::write_file(token_file(), "abc\n");
  chmod(token_file().c_str(), 0600);
  const test::CommandResult r = refused_serve(
      {"serve", "--db", db(), "--listen", "127.0.0.1:0", "--token-file", token_file()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no strong token"), std::string::npos) << r.err;
  EXPECT_EQ(test::count_of(r.err, "\n"), 1) << r.err;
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
