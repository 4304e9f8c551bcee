// deburr serve as a process, for what only a process shows: its token file
// and what it prints, its exit status when it cannot start or is refused,
// and readers beside a worker process. The HTTP API's own behaviour is
// tested in-process (tests/api/http_api_test.cpp).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <regex>
#include <thread>

#include "api/httplib.hpp"
#include "support/run_command.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"

namespace deburr {
namespace {

using test::run_deburr;

class Serve : public test::TempDirTest {
 protected:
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

  std::string token() const {
    std::string t = test::read_file(token_file());
    while (!t.empty() && t.back() == '\n') t.pop_back();
    return t;
  }

  test::Background server_;
  int port_ = 0;
};

// Needs a process: the token file is made by the command, which prints the token.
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

// Needs a process: a command that cannot start exits 2 with the files as they were.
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

// Needs a process: two servers, the second of which exits 2.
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

// Needs a process: the command refuses the token file in one line and exits 2.
TEST_F(Serve, AWeakTokenIsRefused) {
  test::write_file(token_file(), "abc\n");
  chmod(token_file().c_str(), 0600);
  const test::CommandResult r = refused_serve(
      {"serve", "--db", db(), "--listen", "127.0.0.1:0", "--token-file", token_file()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no strong token"), std::string::npos) << r.err;
  EXPECT_EQ(test::count_of(r.err, "\n"), 1) << r.err;
}

// Needs a process: the command checks its --listen address and --no-token
// before it starts the server, and exits 2 (Api.WithoutATokenWritesAreRefused
// tests the writes).
TEST_F(Serve, WithoutATokenOnlyLoopbackIsServed) {
  start({"--no-token"});
  const test::CommandResult wide =
      run_deburr({"serve", "--db", db(), "--listen", "0.0.0.0:0", "--no-token"});
  EXPECT_EQ(wide.status, 2);
  EXPECT_NE(wide.err.find("for a loopback address only"), std::string::npos) << wide.err;
  const test::CommandResult bad = run_deburr({"serve", "--db", db(), "--listen", "8080"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("is not an address"), std::string::npos) << bad.err;
}

// Needs a process: the command refuses the token file and exits 2.
TEST_F(Serve, ATokenFileOthersMayReadIsRefused) {
  test::write_file(token_file(), "secret\n");
  chmod(token_file().c_str(), 0644);
  const test::CommandResult r =
      run_deburr({"serve", "--db", db(), "--listen", "127.0.0.1:0", "--token-file", token_file()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("chmod 600"), std::string::npos) << r.err;
}

// Readers polling every endpoint while a worker trains and commits beside
// them: every answer is 200, none says "locked". Needs processes: the server
// and the worker lock one SQLite file each from a process of its own.
TEST_F(Serve, ManyReadersBesideAWorkerSeeNoLockedDatabase) {
  ASSERT_EQ(run_deburr({"train", "--db", db(), "--generations", "6", "--quiet"}).status, 0);
  ASSERT_EQ(run_deburr({"train", "--db", db(), "--generations", "4", "--seed", "2", "--name",
                        "second", "--quiet"})
                .status,
            0);
  start();
  httplib::Result submitted =
      httplib::Client("127.0.0.1", port_)
          .Post("/api/jobs?seeds=1-2", {{"Authorization", "Bearer " + token()}},
                "[es]\npopulation = 30\n[stop]\nmax_generations = 40\n", "application/toml");
  ASSERT_TRUE(submitted);
  ASSERT_EQ(submitted->status, 201) << submitted->body;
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
