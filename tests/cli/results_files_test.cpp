// Results files that deburr must refuse as they are opened, through the
// commands a user runs: the refusal is one line, exit status 2, and leaves
// the file, and the log beside it, byte for byte as they were.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "support/run_command.hpp"
#include "support/temp_dir_test.hpp"

namespace deburr {
namespace {

using test::run_deburr;

class ResultsFiles : public test::TempDirTest {
 protected:
  // A results file holding one finished run, run 1.
  std::string trained(const std::string& name) const {
    const std::string path = dir + "/" + name;
    const test::CommandResult r =
        run_deburr({"train", "--db", path, "--generations", "1", "--population", "4", "-q"});
    EXPECT_EQ(r.status, 0) << r.err;
    return path;
  }

  // Every command that opens a results file for writing, on `db`.
  std::vector<std::vector<std::string>> writes(const std::string& db) const {
    const std::string job = dir + "/job.toml";
    test::write_file(job, "[stop]\nmax_generations = 1\n");
    std::vector<std::vector<std::string>> commands = {
        {"train", "--generations", "1", "--population", "4", "-q"},
        {"resume", "1"},
        {"refine", "1"},
        {"submit", job},
        {"worker", "--once"},
        {"cancel", "1"}};
    for (std::vector<std::string>& command : commands) command.insert(command.end(), {"--db", db});
    return commands;
  }
};

void expect_refused(const std::vector<std::string>& command, const std::string& mention) {
  const test::CommandResult r = run_deburr(command);
  EXPECT_EQ(r.status, 2) << command[0] << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << command[0] << ": " << r.err;
  EXPECT_NE(r.err.find(mention), std::string::npos) << command[0] << ": " << r.err;
}

// Commits left in the log beside a file, as a writer killed before its
// checkpoint leaves them; the file then claims a page it does not have. A
// write refuses the file as damaged, and SQLite's checkpoint when the last
// connection closes must not fold the log into it: a file restored from a
// copy beside another file's log was rewritten by the command that refused
// it ("nothing was written"), and the log was gone.
TEST_F(ResultsFiles, AWriteRefusedAtTheOpenLeavesTheFileAndItsLogAsTheyWere) {
  const std::string source = trained("source.db");
  const std::string db = dir + "/runs.db";
  sqlite3* writer = nullptr;
  ASSERT_EQ(sqlite3_open(source.c_str(), &writer), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(writer, "PRAGMA wal_autocheckpoint = 0; UPDATE runs SET name = 'renamed'",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  std::filesystem::copy_file(source + "-wal", db + "-wal");
  sqlite3_close(writer);
  std::string file = test::read_file(source);
  const std::size_t pages = file.size() / 4096;
  for (int byte = 0; byte < 4; ++byte) {  // the page count in the header, big-endian, one more
    file[28 + byte] = static_cast<char>(((pages + 1) >> (8 * (3 - byte))) & 0xff);
  }
  file += std::string(4096, '\0');
  test::write_file(db, file);
  const std::string log = test::read_file(db + "-wal");
  ASSERT_FALSE(log.empty());
  for (const std::vector<std::string>& command : writes(db)) {
    expect_refused(command, "is damaged");
    EXPECT_TRUE(test::read_file(db) == file) << command[0] << " changed the file";
    EXPECT_TRUE(test::read_file(db + "-wal") == log) << command[0] << " changed the log";
  }
}

// A named pipe as --db: SQLite's open of it waited for a writer for ever
// (runs, show, serve). A results file must be a regular file; anything else
// is refused before SQLite opens it. Run under timeout(1), so that a hang
// fails the test (status 124) instead of stopping the suite.
TEST_F(ResultsFiles, ANamedPipeIsRefusedInOneLineNotWaitedOn) {
  const std::string pipe = dir + "/pipe.db";
  ASSERT_EQ(mkfifo(pipe.c_str(), 0644), 0);
  for (const std::vector<std::string>& command :
       {std::vector<std::string>{"runs"},
        {"show", "1"},
        {"train", "--generations", "1", "--population", "4", "-q"},
        {"serve", "--listen", "127.0.0.1:0", "--no-token"}}) {
    std::vector<std::string> args = {"20", DEBURR_BINARY};
    args.insert(args.end(), command.begin(), command.end());
    args.insert(args.end(), {"--db", pipe});
    test::Background process = test::start_program("/usr/bin/timeout", args);
    const test::CommandResult r = test::wait_deburr(process);
    EXPECT_EQ(r.status, 2) << command[0] << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << command[0] << ": " << r.err;
    EXPECT_NE(r.err.find("'" + pipe + "' is a named pipe, not a results database"),
              std::string::npos)
        << command[0] << ": " << r.err;
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);  // nothing made beside it
}

}  // namespace
}  // namespace deburr
