// Opening results databases: new, not SQLite, of a newer schema, another
// application's, read-only and locked; none of the bad ones is changed.
#include "storage/database.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "storage/run_store.hpp"
#include "storage/schema.hpp"
#include "support/error_message.hpp"
#include "support/run_command.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"

namespace deburr {
namespace {

void run_sql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
}

class DatabaseFiles : public test::TempDirTest {};

// While it lives, the default VFS is a copy of SQLite's whose files each get
// a copy of their methods with xSync logged: which kind of file SQLite
// syncs, in order (the folder's sync is part of a file's first).
class SyncLog {
 public:
  SyncLog() : base_(sqlite3_vfs_find(nullptr)), vfs_(*base_) {
    vfs_.zName = "deburr-test-sync-log";
    vfs_.xOpen = &SyncLog::open;
    current_ = this;
    sqlite3_vfs_register(&vfs_, 1);
  }
  ~SyncLog() {
    sqlite3_vfs_register(base_, 1);
    sqlite3_vfs_unregister(&vfs_);
    current_ = nullptr;
  }
  SyncLog(const SyncLog&) = delete;
  SyncLog& operator=(const SyncLog&) = delete;

  std::vector<std::string> synced;  // "file", "log" or "journal"

 private:
  static int open(sqlite3_vfs*, const char* name, sqlite3_file* file, int flags, int* out) {
    SyncLog& log = *current_;
    const int code = log.base_->xOpen(log.base_, name, file, flags, out);
    if (code != SQLITE_OK || file->pMethods == nullptr) return code;
    const char* kind = (flags & SQLITE_OPEN_MAIN_DB) ? "file"
                       : (flags & SQLITE_OPEN_WAL)   ? "log"
                                                     : "journal";
    log.opened_[file] = {kind, file->pMethods};
    auto [copy, added] = log.methods_.try_emplace(file->pMethods, *file->pMethods);
    if (added) copy->second.xSync = &SyncLog::sync;
    file->pMethods = &copy->second;
    return code;
  }
  static int sync(sqlite3_file* file, int flags) {
    SyncLog& log = *current_;
    const Opened& opened = log.opened_.at(file);
    log.synced.push_back(opened.kind);
    return opened.base_methods->xSync(file, flags);
  }

  struct Opened {
    std::string kind;
    const sqlite3_io_methods* base_methods;  // SQLite's own, which the copy forwards to
  };
  static inline SyncLog* current_ = nullptr;
  sqlite3_vfs* base_;
  sqlite3_vfs vfs_;
  std::map<const sqlite3_io_methods*, sqlite3_io_methods> methods_;  // SQLite's → the copy
  std::map<const sqlite3_file*, Opened> opened_;
};

// A new file is switched to WAL and given its schema without a sync; its
// first checkpoint, at the close, syncs the log before it writes into the
// file, and then the file.
TEST_F(DatabaseFiles, ANewFileIsMadeWithoutSyncsAndItsCheckpointSyncsTheLogFirst) {
  SyncLog log;
  const std::string path = dir + "/new.db";
  {
    Database db(path, Database::Access::write);
    EXPECT_EQ(log.synced, std::vector<std::string>{});
  }
  EXPECT_EQ(log.synced, (std::vector<std::string>{"log", "file"}));
  EXPECT_EQ(test::sql_value(path, "PRAGMA user_version"), std::to_string(kSchemaVersion));
}

TEST_F(DatabaseFiles, NewFileGetsTheSchemaInWalMode) {
  const std::string path = dir + "/new.db";
  { Database db(path, Database::Access::write); }
  EXPECT_EQ(test::sql_value(path, "PRAGMA user_version"), std::to_string(kSchemaVersion));
  EXPECT_EQ(test::sql_value(path, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM sqlite_master WHERE type = 'table'"), "9");
  // Opening again keeps it as it is.
  { Database db(path, Database::Access::write); }
  EXPECT_EQ(test::sql_value(path, "PRAGMA user_version"), std::to_string(kSchemaVersion));
}

// A new file's schema is written without syncs; what follows it on the same
// connection, the runs, must be synced as in any other file (NORMAL is 1).
TEST_F(DatabaseFiles, ANewFilesConnectionSyncsAfterItsSchema) {
  const std::string path = dir + "/new.db";
  for (int opening = 0; opening < 2; ++opening) {  // new, then existing
    Database db(path, Database::Access::write);
    Statement synchronous = db.prepare("PRAGMA synchronous");
    ASSERT_TRUE(synchronous.step());
    EXPECT_EQ(synchronous.column_int(0), 1) << "opening " << opening;
  }
}

// A new file and a file of an older version, migrated, both end with what
// replaying every migration on an empty database makes.
TEST_F(DatabaseFiles, ANewFileAndAMigratedOneHoldTheSchemaTheMigrationsMake) {
  const std::string replayed = dir + "/replayed.db";
  std::string all;
  for (std::string_view migration : kMigrations) all += migration;
  run_sql(replayed, all);
  const std::string fresh = dir + "/fresh.db";
  { Database db(fresh, Database::Access::write); }
  const std::string v1 = dir + "/v1.db";
  run_sql(v1, std::string(kMigrations[0]) + "PRAGMA user_version = 1;");
  {
    Database db(v1, Database::Access::write);
    db.transaction([] {});
  }
  const std::string schema = "SELECT type, name, tbl_name, sql FROM sqlite_master ORDER BY name";
  const std::vector<std::string> expected = test::sql_rows(replayed, schema);
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(test::sql_rows(fresh, schema), expected);
  EXPECT_EQ(test::sql_rows(v1, schema), expected);
}

TEST_F(DatabaseFiles, AnEmptyFileIsInitialised) {
  const std::string path = dir + "/empty.db";
  test::write_file(path, "");
  { Database db(path, Database::Access::write); }
  EXPECT_EQ(test::sql_value(path, "PRAGMA user_version"), std::to_string(kSchemaVersion));
}

TEST_F(DatabaseFiles, ForeignKeysAreEnforced) {
  const std::string path = dir + "/fk.db";
  Database db(path, Database::Access::write);
  EXPECT_THROW(db.exec("INSERT INTO generations (run_id, gen, best, mean, stddev, best_index, "
                       "evaluated, evaluations, wall_seconds, optimizer_state, committed_at) "
                       "VALUES (42, 0, 0, 0, 0, 0, 0, 0, 0, '{}', 'now')"),
               StorageError);
}

TEST_F(DatabaseFiles, NotSqliteIsRefusedAndLeftAlone) {
  const std::string path = dir + "/notes.txt";
  std::string text = "These are my notes, not a database.\n";
  for (int i = 0; i < 200; ++i) text += "line " + std::to_string(i) + "\n";
  test::write_file(path, text);
  for (Database::Access access : {Database::Access::write, Database::Access::read}) {
    std::string error = test::message_of<StorageError>([&] { Database db(path, access); });
    EXPECT_NE(error.find("not a deburr results database"), std::string::npos) << error;
  }
  EXPECT_EQ(test::read_file(path), text);
}

TEST_F(DatabaseFiles, NewerSchemaIsRefusedAndLeftAlone) {
  const std::string path = dir + "/future.db";
  { Database db(path, Database::Access::write); }
  run_sql(path, "PRAGMA user_version = 99");
  const std::string before = test::read_file(path);
  for (Database::Access access : {Database::Access::write, Database::Access::read}) {
    std::string error = test::message_of<StorageError>([&] { Database db(path, access); });
    EXPECT_NE(error.find("schema version 99, newer than this deburr knows (" +
                         std::to_string(kSchemaVersion) + ")"),
              std::string::npos)
        << error;
  }
  EXPECT_EQ(test::read_file(path), before);
}

TEST_F(DatabaseFiles, AnOlderSchemaIsMigratedAndKeepsItsRuns) {
  const std::string path = dir + "/v1.db";
  run_sql(path, std::string(kMigrations[0]) + "PRAGMA user_version = 1;" +
                    "INSERT INTO runs (name, optimizer, seed, job_given, job_resolved, case_names, "
                    "status, program_version, threads, started_at, updated_at) VALUES "
                    "('old', 'es', 3, '', '{}', '[]', 'finished', '0.0.9', 2, 'then', 'then');");
  {
    Database db(path, Database::Access::write);
    db.transaction([] {});
  }
  EXPECT_EQ(test::sql_value(path, "PRAGMA user_version"), std::to_string(kSchemaVersion));
  EXPECT_EQ(test::sql_value(path, "SELECT name || ' ' || seed FROM runs"), "old 3");
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM refinements"), "0");
  // Reading never migrates.
  const std::string v1 = dir + "/v1-read.db";
  run_sql(v1, std::string(kMigrations[0]) + "PRAGMA user_version = 1;");
  { Database db(v1, Database::Access::read); }
  EXPECT_EQ(test::sql_value(v1, "PRAGMA user_version"), "1");
}

// Opening an older file for writing changes nothing: its first transaction
// migrates it, and one that fails takes the migration back with it, so a
// command refused before its first write leaves the file as it was.
TEST_F(DatabaseFiles, AnOlderSchemaIsMigratedByTheFirstTransactionThatCommits) {
  const std::string path = dir + "/v1.db";
  run_sql(path, std::string(kMigrations[0]) + "PRAGMA user_version = 1;");
  const std::string before = test::read_file(path);
  for (Database::Access access : {Database::Access::write, Database::Access::update}) {
    Database db(path, access);
    EXPECT_THROW(db.transaction([] { throw InputError("refused"); }), InputError);
  }
  EXPECT_EQ(test::read_file(path), before);
  Database db(path, Database::Access::update);
  RunStore store(db);
  EXPECT_GT(store.create_run({"x", "es", "line", 1, "", "{}", {}, "t", 1}, new_lease({})), 0);
  EXPECT_EQ(test::sql_value(path, "PRAGMA user_version"), std::to_string(kSchemaVersion));
}

TEST_F(DatabaseFiles, AnotherApplicationsDatabaseIsRefused) {
  const std::string path = dir + "/other.db";
  run_sql(path, "CREATE TABLE recipes (name TEXT); INSERT INTO recipes VALUES ('soup')");
  const std::string before = test::read_file(path);
  std::string error =
      test::message_of<StorageError>([&] { Database db(path, Database::Access::write); });
  EXPECT_NE(error.find("not a deburr one"), std::string::npos) << error;
  EXPECT_EQ(test::read_file(path), before);
}

TEST_F(DatabaseFiles, TemporaryAndUriNamesAreRefused) {
  for (const std::string name : {"", ":memory:", "file:x.db", "file::memory:"}) {
    for (Database::Access access : {Database::Access::write, Database::Access::read}) {
      std::string error = test::message_of<StorageError>([&] { Database db(name, access); });
      EXPECT_NE(error.find("is not a results file"), std::string::npos) << name << ": " << error;
    }
  }
}

TEST_F(DatabaseFiles, MissingFileForReadingIsAnError) {
  std::string error = test::message_of<StorageError>(
      [&] { Database db(dir + "/none.db", Database::Access::read); });
  EXPECT_NE(error.find("run 'deburr train' or 'deburr submit' first"), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(dir + "/none.db"));
}

TEST_F(DatabaseFiles, ReadOnlyFileIsRefusedForWriting) {
  const std::string path = dir + "/ro.db";
  { Database db(path, Database::Access::write); }
  // Root ignores permission bits; the immutable attribute stops it too.
  const bool root = geteuid() == 0;
  if (root) {
    if (std::system(("chattr +i " + path + " 2>/dev/null").c_str()) != 0) {
      GTEST_SKIP() << "cannot make a file read-only for root here (chattr)";
    }
  } else {
    std::filesystem::permissions(path, std::filesystem::perms::owner_read);
  }
  const std::string before = test::read_file(path);
  std::string error =
      test::message_of<StorageError>([&] { Database db(path, Database::Access::write); });
  if (root) std::system(("chattr -i " + path).c_str());
  EXPECT_NE(error.find("read-only"), std::string::npos) << error;
  EXPECT_EQ(test::read_file(path), before);
}

TEST_F(DatabaseFiles, ALockHeldByAnotherProcessIsReportedNotHung) {
  const std::string path = dir + "/locked.db";
  { Database db(path, Database::Access::write); }
  sqlite3* holder = nullptr;
  sqlite3_open(path.c_str(), &holder);
  ASSERT_EQ(sqlite3_exec(holder, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  Database db(path, Database::Access::write);
  RunStore store(db);
  std::string error = test::message_of<StorageError>([&] {
    store.create_run({"x", "es", "line", 1, "", "{}", {}, "t", 1}, new_lease({}));
  });
  EXPECT_NE(error.find("locked by another process"), std::string::npos) << error;
  sqlite3_exec(holder, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(holder);
  // Free again, it works.
  EXPECT_GT(store.create_run({"x", "es", "line", 1, "", "{}", {}, "t", 1}, new_lease({})), 0);
}

}  // namespace
}  // namespace deburr
