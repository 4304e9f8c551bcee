#include "database.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include "storage/schema.hpp"

namespace deburr {

namespace {

// Each busy wait lasts this long, and a write transaction is tried this many
// times before the lock is reported.
constexpr int kBusyTimeoutMs = 2000;
constexpr int kBeginAttempts = 5;

// "%XX" for byte c.
std::string fmt_percent(unsigned char c) {
  constexpr char kHex[] = "0123456789ABCDEF";
  return {'%', kHex[c >> 4], kHex[c & 15]};
}

StorageError not_sqlite(const std::string& path) {
  return StorageError("'" + path + "' is not a deburr results database (not an SQLite file)");
}

// What a file that is neither a folder nor a regular file is, for a message.
std::string kind_of_file(const std::filesystem::file_status& status) {
  switch (status.type()) {
    case std::filesystem::file_type::fifo:
      return "a named pipe";
    case std::filesystem::file_type::socket:
      return "a socket";
    case std::filesystem::file_type::block:
    case std::filesystem::file_type::character:
      return "a device";
    default:
      return "a special file";
  }
}

}  // namespace

Database::Database(const std::string& path, Access access) : path_(path) {
  namespace fs = std::filesystem;
  // SQLite takes "" and ":memory:" as temporary databases, and "file:..." as
  // a URI: a run stored there would be lost when the program ends.
  if (path.empty() || path == ":memory:" || path.rfind("file:", 0) == 0) {
    throw StorageError("'" + path +
                       "' is not a results file: name a file, e.g. --db runs.db (SQLite's "
                       "temporary and URI names are refused, since nothing would be kept)");
  }
  std::error_code error;  // a name too long for a path, or a loop of links, is no file either
  const fs::file_status status = fs::status(path, error);
  if (fs::is_directory(status) || path.back() == '/') {
    throw StorageError("'" + path + "' is a folder, not a results database");
  }
  // SQLite would wait for ever on a named pipe, and write beside a device.
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    throw StorageError("'" + path + "' is " + kind_of_file(status) +
                       ", not a results database: name a regular file with --db");
  }
  if (access != Access::write && !fs::exists(status)) {
    throw StorageError(
        "no results database '" + path +
        "': run 'deburr train' or 'deburr submit' first, or name the file with --db");
  }
  int flags = access == Access::read    ? SQLITE_OPEN_READONLY
              : access == Access::write ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE
                                        : SQLITE_OPEN_READWRITE;
  open(path, flags);
  try {
    // SQLite takes a file shorter than its header for an empty one and would
    // make it a results file; its first bytes tell an SQLite file.
    if (!empty_or_sqlite()) throw not_sqlite(path);
    if (access == Access::read && !readable_in_place()) open_immutable();
    if (access != Access::read && sqlite3_db_readonly(db_, "main") == 1) {
      throw StorageError("results database '" + path +
                         "' is read-only: make it writable or choose another file with --db");
    }
    // Reading the schema version is the first access: it tells a file that is
    // not SQLite, and nothing has been written yet.
    const int version = schema_version();
    if (version > deburr::kSchemaVersion) refuse_unusable(version);
    exec("PRAGMA foreign_keys = ON");
    // In WAL mode, NORMAL makes a commit durable against a crash or kill of
    // the process without an fsync per generation; a power cut can lose the
    // last commits, never the file's consistency.
    exec("PRAGMA synchronous = NORMAL");
    if (access != Access::write && version == 0) {
      throw StorageError("'" + path + "' holds no deburr results");
    }
    if (access == Access::read) refuse_damaged_reading();
    if (access != Access::read) {
      if (version > 0 && access != Access::update_checked) refuse_damaged();
      // Migrating waits for the first transaction, which is the command's
      // first write: a command refused before it leaves the file as it was.
      if (version == 0) {
        create_schema();
      } else {
        migration_pending_ = version < deburr::kSchemaVersion;
      }
    }
  } catch (...) {
    close();
    throw;
  }
}

Database::~Database() { close(); }

void Database::open(const std::string& name, int flags) {
  int code = sqlite3_open_v2(name.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (code != SQLITE_OK) {
    std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    close();
    throw StorageError("cannot open results database '" + path_ + "': " + message);
  }
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  sqlite3_commit_hook(
      db_,
      [](void* committed) {
        *static_cast<bool*>(committed) = true;
        return 0;  // let the commit go on
      },
      &committed_);
}

bool Database::empty_or_sqlite() {
  // Read through SQLite's own descriptor: a second one, opened and closed
  // here, would drop every lock this process holds on the file (POSIX locks
  // belong to the process, and closing any descriptor of the file releases
  // them all), and another process, taking itself for the last, would
  // checkpoint and delete the log this one goes on writing to: two trainings
  // creating one file lost one's commits in 1 trial of 15.
  // The size comes from the file's status (SQLite reports a 1-byte file
  // as empty), which opens nothing.
  std::error_code error;
  if (std::filesystem::file_size(path_, error) == 0 || error) return true;
  sqlite3_file* file = nullptr;
  if (sqlite3_file_control(db_, "main", SQLITE_FCNTL_FILE_POINTER, &file) != SQLITE_OK ||
      file == nullptr || file->pMethods == nullptr) {
    return true;  // what cannot be read is left for SQLite to report
  }
  char start[kSqliteHeader.size()] = {};  // a short read leaves the rest zero
  const int code = file->pMethods->xRead(file, start, sizeof start, 0);
  if (code != SQLITE_OK && code != SQLITE_IOERR_SHORT_READ) return true;
  return std::string_view(start, sizeof start) == kSqliteHeader;
}

void Database::close() {
  // The last connection to close folds the log into the file (a
  // checkpoint). One that committed nothing (a refused command, a read)
  // must leave both as they were: a log that is not the file's own (a file
  // restored from a copy beside another's log) would be written into the
  // file by the very command that refused it as damaged.
  if (db_ != nullptr && !committed_) {
    sqlite3_db_config(db_, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr);
  }
  sqlite3_close(db_);
  db_ = nullptr;
}

bool Database::readable_in_place() {
  sqlite3_stmt* stmt = nullptr;
  int code = sqlite3_prepare_v2(db_, "PRAGMA user_version", -1, &stmt, nullptr);
  if (code == SQLITE_OK) code = sqlite3_step(stmt);
  sqlite3_finalize(stmt);
  return (code & 0xff) != SQLITE_CANTOPEN;
}

void Database::open_immutable() {
  namespace fs = std::filesystem;
  // Reading a file in WAL mode needs its -shm file, which SQLite creates
  // beside it; in a folder nobody can write, nobody can be writing the file
  // either, so it is read as immutable, unless a log holds commits that only
  // a writable folder lets SQLite read.
  std::error_code error;
  if (fs::file_size(path_ + "-wal", error) > 0 && !error) {
    throw StorageError("results database '" + path_ +
                       "' has commits in its write-ahead log that cannot be read in a folder "
                       "deburr cannot write: copy the file with its -wal file to a writable one");
  }
  // A URI, with every byte that could read as URI syntax percent-encoded.
  std::string uri = "file:";
  for (unsigned char c : fs::absolute(path_).string()) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      uri += static_cast<char>(c);
    } else {
      uri += fmt_percent(c);
    }
  }
  close();
  open(uri + "?immutable=1", SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
}

void Database::fail(int code, std::string_view doing) const {
  const std::string file = "results database '" + path_ + "'";
  switch (code & 0xff) {
    case SQLITE_FULL:
      throw StorageError("disk full while writing " + file +
                         ": nothing stored was lost; free space, then 'deburr resume' the run");
    case SQLITE_READONLY:
      throw StorageError(file + " is read-only: make it writable or choose another file with --db");
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      throw StorageError(file + " is locked by another process; try again when it is free");
    case SQLITE_NOTADB:
      throw not_sqlite(path_);
    case SQLITE_CORRUPT:
      throw_damaged(sqlite3_errmsg(db_), "");
    default:
      throw StorageError(file + ": " + std::string(doing) + " failed: " + sqlite3_errmsg(db_));
  }
}

void Database::exec(std::string_view sql) {
  // Errors name the statement by its first words, on one line.
  std::string words;
  for (char c : sql.substr(0, 200)) {
    const bool blank = std::isspace(static_cast<unsigned char>(c)) != 0;
    if (blank && (words.empty() || words.back() == ' ')) continue;
    words += blank ? ' ' : c;
    if (words.size() >= 40) break;
  }
  check(sqlite3_exec(db_, std::string(sql).c_str(), nullptr, nullptr, nullptr), words);
}

Statement Database::prepare(std::string_view sql) {
  sqlite3_stmt* stmt = nullptr;
  check(sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt, nullptr),
        "preparing a query");
  return Statement(*this, stmt);
}

int Database::schema_version() {
  Statement version = prepare("PRAGMA user_version");
  version.step();
  return static_cast<int>(version.column_int(0));
}

int Database::table_count() {
  Statement tables = prepare("SELECT count(*) FROM sqlite_master");
  tables.step();
  return static_cast<int>(tables.column_int(0));
}

void Database::begin() {
  int code = SQLITE_BUSY;
  for (int attempt = 0; attempt < kBeginAttempts && (code & 0xff) == SQLITE_BUSY; ++attempt) {
    code = sqlite3_exec(db_, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr);
  }
  check(code, "starting a transaction");
  if (!migration_pending_) return;
  try {
    migrate();
  } catch (...) {
    rollback();
    throw;
  }
}

void Database::commit() {
  int code = SQLITE_BUSY;
  for (int attempt = 0; attempt < kBeginAttempts && (code & 0xff) == SQLITE_BUSY; ++attempt) {
    code = sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
  }
  if (code != SQLITE_OK) {
    // The error is taken before the rollback, which would replace SQLite's message.
    try {
      check(code, "committing");
    } catch (...) {
      rollback();
      throw;
    }
  }
  migration_pending_ = false;  // begin() migrated, if it had to
}

void Database::rollback() { sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr); }

void Database::refuse_unusable(int version) {
  if (version > deburr::kSchemaVersion) {
    throw StorageError("results database '" + path_ + "' has schema version " +
                       std::to_string(version) + ", newer than this deburr knows (" +
                       std::to_string(deburr::kSchemaVersion) + "): use a newer deburr");
  }
  if (version == 0 && table_count() > 0) {
    throw StorageError(
        "'" + path_ +
        "' is an SQLite database but not a deburr one: choose another file with --db");
  }
}

std::string Database::first_problem(std::string_view scope) {
  Statement check = prepare("PRAGMA quick_check(" + std::string(scope) + ")");
  std::string verdict = check.step() ? check.column_text(0) : "no answer";
  if (verdict == "ok") return {};
  constexpr std::string_view kHeading = "*** in database main ***\n";
  if (verdict.starts_with(kHeading)) verdict.erase(0, kHeading.size());
  std::replace(verdict.begin(), verdict.end(), '\n', ' ');
  return verdict;
}

void Database::throw_damaged(std::string_view problem, std::string_view outcome) const {
  throw StorageError("results database '" + path_ + "' is damaged (" + std::string(problem) +
                     "): " + std::string(outcome) +
                     "restore it from a copy, or choose another file with --db");
}

void Database::refuse_damaged() {
  // Appending to a damaged file could spread the damage into what it still
  // holds intact; quick_check reads every page once (docs/SCHEMA.md: its cost).
  const std::string problem = first_problem("1");
  if (!problem.empty()) throw_damaged(problem, "nothing was written; ");
}

void Database::refuse_damaged_reading() {
  // What a read can afford on a file of any size (docs/SCHEMA.md: its
  // cost): quick_check of every table but the two that hold a row per
  // individual, which are nearly all of a large file, and of those two
  // every page's header and cells, which SQLite checks (cell_size_check) as
  // it counts their rows without decoding them; quick_check then names the
  // problem.
  exec("PRAGMA cell_size_check = ON");
  std::vector<std::string> tables;
  {
    Statement names = prepare("SELECT name FROM sqlite_schema WHERE type = 'table'");
    while (names.step()) tables.push_back(names.column_text(0));
  }
  for (const std::string& table : tables) {
    const std::string quoted = "'" + table + "'";  // deburr's own names: no quote in them
    std::string problem;
    if (table == "individuals" || table == "results") {
      try {
        prepare("SELECT count(*) FROM " + table).step();
      } catch (const StorageError&) {
        problem = first_problem(quoted);
        if (problem.empty()) throw;
      }
    } else {
      problem = first_problem(quoted);
    }
    if (!problem.empty()) throw_damaged(problem, "");
  }
}

void Database::create_schema() {
  // Tables in a file of version 0 are another application's (refused
  // unchanged), unless another process has just given the file deburr's
  // schema: the version, read again after the tables, tells which.
  if (table_count() > 0) {
    const int version = schema_version();
    refuse_unusable(version);
    migration_pending_ = version < deburr::kSchemaVersion;
    return;
  }
  // WAL first, so that the schema commits to the log like every later write
  // and no file ever holds it in another mode; then every migration, in
  // order, under the write lock (a second process making the file at the
  // same moment finds it made, and has nothing to do). Neither is synced
  // (the switch would take three syncs, the log's first commit two: 3 to 6 ms
  // of a new file's 10, 1-2% of the README's main job; docs/BENCHMARKS.md):
  // SQLite's first checkpoint syncs the log, and the folder that holds it,
  // before it writes into the file, and a power cut before then can lose
  // the file, as it can lose a file's last commits (docs/SCHEMA.md). The
  // setting can change only outside a transaction, so it is NORMAL again
  // however this ends.
  struct SyncedAgain {
    sqlite3* db;
    // Fails only inside a transaction, and transaction() has ended its own.
    ~SyncedAgain() { sqlite3_exec(db, "PRAGMA synchronous = NORMAL", nullptr, nullptr, nullptr); }
  };
  exec("PRAGMA synchronous = OFF");
  const SyncedAgain synced_again{db_};
  use_wal();
  migration_pending_ = true;
  transaction([] {});
}

void Database::migrate() {
  // Read under the write lock: another process may have created or migrated
  // the file since it was opened, and then there is less, or nothing, to do.
  const int version = schema_version();
  refuse_unusable(version);
  if (version == deburr::kSchemaVersion) return;
  for (int next = version + 1; next <= deburr::kSchemaVersion; ++next) {
    exec(kMigrations[next - 1]);
  }
  exec("PRAGMA user_version = " + std::to_string(deburr::kSchemaVersion));
}

void Database::use_wal() {
  // WAL lets readers query while a run writes. SQLite switches only outside a
  // transaction and refuses at once, without a busy wait, while another
  // connection (a second process that just opened the new file) is writing;
  // a file that is in WAL mode already stays as it is.
  constexpr int kAttempts = 100;
  int code = SQLITE_BUSY;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    code = sqlite3_exec(db_, "PRAGMA journal_mode = WAL", nullptr, nullptr, nullptr);
    if ((code & 0xff) != SQLITE_BUSY && (code & 0xff) != SQLITE_LOCKED) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  check(code, "switching to WAL");
}

Statement& Statement::bind(int index, double value) {
  db_->check(sqlite3_bind_double(stmt_, index, value), "binding a value");
  return *this;
}

Statement& Statement::bind(int index, std::int64_t value) {
  db_->check(sqlite3_bind_int64(stmt_, index, value), "binding a value");
  return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
  db_->check(sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()),
                               SQLITE_TRANSIENT),
             "binding a value");
  return *this;
}

Statement& Statement::bind(int index, std::nullopt_t) {
  db_->check(sqlite3_bind_null(stmt_, index), "binding a value");
  return *this;
}

bool Statement::step() {
  int code = sqlite3_step(stmt_);
  db_->check(code, "reading");
  return code == SQLITE_ROW;
}

void Statement::run() {
  step();
  reset();
}

void Statement::run_keeping_bindings() {
  step();
  sqlite3_reset(stmt_);
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::string Statement::column_text(int column) const {
  const unsigned char* text = sqlite3_column_text(stmt_, column);
  return text ? std::string(reinterpret_cast<const char*>(text)) : std::string();
}

}  // namespace deburr
