// Database: one SQLite connection to a deburr results file, opened with its
// checks (is it SQLite, is its schema one this program knows), in WAL mode
// with foreign keys on, and with busy waiting so that a reader and the
// writer of a run never see "database is locked" in normal use.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/enum_names.hpp"
#include "core/input_error.hpp"

namespace deburr {

// The first 16 bytes of every SQLite file, and so of every results file.
inline constexpr std::string_view kSqliteHeader{"SQLite format 3\0", 16};

// A storage problem the user can act on (not SQLite, newer schema, read-only,
// locked, disk full); its message is one line naming the file.
class StorageError : public InputError {
 public:
  using InputError::InputError;
};

class Statement;

class Database {
 public:
  enum class Access {
    // Create the file and its schema if there is none. An older schema is
    // migrated by the first transaction (see transaction()).
    write,
    // The file must exist and hold a deburr schema; an older one is migrated
    // by the first transaction. Nothing is created.
    update,
    read,  // the file must exist and hold a deburr schema; never written
    // As update, without the integrity check: a further connection of a
    // process that has just checked the file (a heartbeat, which must not
    // spend seconds reading a large file's every page).
    update_checked,
  };

  Database(const std::string& path, Access access);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  const std::string& path() const { return path_; }

  // Runs SQL without results.
  void exec(std::string_view sql);

  Statement prepare(std::string_view sql);

  // Runs `body` in one IMMEDIATE transaction: committed if it returns,
  // rolled back if it throws. The first one of a file of an older schema
  // migrates it first, in the same transaction: a command that fails before
  // it writes, or whose first write fails, leaves the file as it was.
  // Within an enclosing transaction, `body` is a part of it (a savepoint):
  // undone if it throws, and committed or rolled back with the enclosing one.
  template <typename Body>
  void transaction(Body&& body) {
    if (sqlite3_get_autocommit(db_) == 0) {
      exec("SAVEPOINT part");
      try {
        body();
      } catch (...) {
        exec("ROLLBACK TO part");
        exec("RELEASE part");
        throw;
      }
      exec("RELEASE part");
      return;
    }
    begin();
    try {
      body();
    } catch (...) {
      rollback();
      throw;
    }
    commit();
  }

  int schema_version();

  // Throws StorageError for an SQLite result code that is an error. Inline:
  // storing a generation checks every value it binds.
  void check(int code, std::string_view doing) const {
    if (code != SQLITE_OK && code != SQLITE_ROW && code != SQLITE_DONE) fail(code, doing);
  }

 private:
  [[noreturn]] void fail(int code, std::string_view doing) const;
  // Opens `name` (a path, or a URI with SQLITE_OPEN_URI) as db_.
  void open(const std::string& name, int flags);
  // Closes db_; without SQLite's checkpoint unless this connection committed.
  void close();
  // Whether the file db_ opened is empty or starts with SQLite's header.
  bool empty_or_sqlite();
  // Whether a read works where the file is; false when SQLite cannot open
  // what reading needs (the -shm file of a WAL-mode file in a read-only folder).
  bool readable_in_place();
  // Reopens the file read-only as immutable; see database.cpp for when that is safe.
  void open_immutable();
  // BEGIN IMMEDIATE, then the pending migration, if any.
  void begin();
  void commit();
  void rollback();
  // The first problem PRAGMA quick_check(`scope`) finds (a table's name, or
  // 1 for the whole file); empty if none.
  std::string first_problem(std::string_view scope);
  // Throws the StorageError of a damaged file: its `problem`, then `outcome`
  // ("nothing was written; ", say) and what to do.
  [[noreturn]] void throw_damaged(std::string_view problem, std::string_view outcome) const;
  // Throws for a file whose pages fail SQLite's quick_check.
  void refuse_damaged();
  // Throws for a file whose damage a read finds in the time it can afford.
  void refuse_damaged_reading();
  // Gives a file of version 0 its schema by every migration in turn, unless
  // another process has just made it (then an older schema it holds is left
  // to the first transaction). Another application's file is refused.
  void create_schema();
  // Brings the schema to kSchemaVersion, within the transaction begun.
  void migrate();
  // Throws for a schema newer than this program's, or another application's file.
  void refuse_unusable(int version);
  // Puts a new, empty file in WAL mode.
  void use_wal();
  int table_count();

  std::string path_;
  sqlite3* db_ = nullptr;
  // Whether the next transaction must migrate first: set when a writer
  // opens a file of an older schema, cleared once a transaction commits.
  bool migration_pending_ = false;
  // Whether a write transaction of this connection has committed.
  bool committed_ = false;
};

// A prepared statement; bind() by 1-based index, step() until it returns false.
class Statement {
 public:
  Statement(Database& db, sqlite3_stmt* stmt) : db_(&db), stmt_(stmt) {}
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(Statement&& other) noexcept : db_(other.db_), stmt_(other.stmt_) {
    other.stmt_ = nullptr;
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, double value);
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, std::nullopt_t);

  // Advances to the next row; false when done.
  bool step();
  // Steps a statement that returns no rows, then resets it for reuse.
  void run();
  void reset();
  // As run(), keeping the values bound: for a caller that binds every
  // parameter before each run.
  void run_keeping_bindings();

  double column_double(int column) const { return sqlite3_column_double(stmt_, column); }
  std::int64_t column_int(int column) const { return sqlite3_column_int64(stmt_, column); }
  std::string column_text(int column) const;
  bool column_is_null(int column) const {
    return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
  }
  // A column holding an enum's name (a state, which the schema's CHECK keeps
  // to the names); a StorageError for any other text.
  template <NamedEnum E>
  E column_enum(int column) const {
    const std::string text = column_text(column);
    if (const std::optional<E> value = parse_enum<E>(text)) return *value;
    throw StorageError("results database '" + db_->path() + "' is damaged: a row holds '" + text +
                       "' where one of " + quoted_alternatives(enum_name_list<E>()) + " belongs");
  }

 private:
  Database* db_;
  sqlite3_stmt* stmt_;
};

}  // namespace deburr
