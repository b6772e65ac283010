// SqlConnection on libsqlite3: one database file, WAL journal, foreign keys on.
#include <sqlite3.h>
#include <unistd.h>
#include <chrono>
#include <thread>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include "aramis/storage/store_url.hpp"
#include "sql_connection.hpp"

namespace aramis::storage {

namespace {

using Kind = StoreError::Kind;

// An existing file that this process may not write, or whose folder it may not write (SQLite needs to create
// its journal there): opened read-only.
bool onlyReadable(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return false;
  const std::filesystem::path dir = std::filesystem::absolute(path, ec).parent_path();
  return ::access(path.c_str(), W_OK) != 0 || ::access(dir.c_str(), W_OK) != 0;
}

// A read-only file in a read-only folder without its -shm: WAL cannot be read through shared memory, so the
// file is opened as immutable (nobody may change it meanwhile, which a read-only folder ensures).
std::string readOnlyName(const std::string& path, int& flags) {
  std::error_code ec;
  const std::string abs = std::filesystem::absolute(path, ec).string();
  const std::filesystem::path dir = std::filesystem::path(abs).parent_path();
  if (std::filesystem::exists(abs + "-shm", ec) || ::access(dir.c_str(), W_OK) == 0) return path;
  std::string uri = "file:";
  for (const char ch : abs) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c == '/' || c == '.' || c == '-' || c == '_') {
      uri += ch;
    } else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", c);
      uri += hex;
    }
  }
  flags |= SQLITE_OPEN_URI;
  return uri + "?immutable=1";
}

class SqliteStatement final : public SqlStatement {
 public:
  SqliteStatement(sqlite3* db, sqlite3_stmt* stmt, std::string where)
      : db_(db), stmt_(stmt), where_(std::move(where)) {}
  ~SqliteStatement() override { sqlite3_finalize(stmt_); }

  void bindNull(int index) override {
    rewind();
    check(sqlite3_bind_null(stmt_, index + 1));
  }
  void bindInt(int index, std::int64_t value) override {
    rewind();
    check(sqlite3_bind_int64(stmt_, index + 1, value));
  }
  void bindDouble(int index, double value) override {
    rewind();
    check(sqlite3_bind_double(stmt_, index + 1, value));
  }
  void bindText(int index, const std::string& value) override {
    rewind();
    check(sqlite3_bind_text(stmt_, index + 1, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT));
  }
  void execute() override {
    rewind();
    ran_ = true;
    pending_ = sqlite3_step(stmt_);
    first_ = true;
    if (pending_ != SQLITE_ROW && pending_ != SQLITE_DONE) fail(pending_);
    changes_ = sqlite3_changes(db_);
    last_id_ = sqlite3_last_insert_rowid(db_);
  }
  bool next() override {
    if (!first_) {
      pending_ = sqlite3_step(stmt_);
      if (pending_ != SQLITE_ROW && pending_ != SQLITE_DONE) fail(pending_);
    }
    first_ = false;
    return pending_ == SQLITE_ROW;
  }
  bool isNull(int column) override { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }
  std::int64_t getInt(int column) override { return sqlite3_column_int64(stmt_, column); }
  double getDouble(int column) override { return sqlite3_column_double(stmt_, column); }
  std::string getText(int column) override {
    const auto* text = sqlite3_column_text(stmt_, column);
    const int n = sqlite3_column_bytes(stmt_, column);
    return text ? std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(n)) : std::string();
  }
  std::int64_t lastInsertId() override { return last_id_; }
  std::int64_t affectedRows() override { return changes_; }

 private:
  // A stepped statement must be reset before it is bound or run again.
  void rewind() {
    if (ran_) sqlite3_reset(stmt_);
    ran_ = false;
  }
  void check(int rc) {
    if (rc != SQLITE_OK) fail(rc);
  }
  [[noreturn]] void fail(int rc) {
    const Kind kind = (rc == SQLITE_IOERR || rc == SQLITE_FULL || rc == SQLITE_CANTOPEN) ? Kind::kIo
                      : rc == SQLITE_CONSTRAINT                                          ? Kind::kBadInput
                                                                                         : Kind::kQuery;
    throw StoreError(kind, where_ + ": " + sqlite3_errmsg(db_));
  }

  sqlite3* db_;
  sqlite3_stmt* stmt_;
  std::string where_;
  int pending_ = SQLITE_DONE;
  bool first_ = true;
  bool ran_ = false;
  std::int64_t changes_ = 0, last_id_ = 0;
};

constexpr int kBusyTimeoutMs = 10000;  // how long a connection waits for another's lock

class SqliteConnection final : public SqlConnection {
 public:
  explicit SqliteConnection(const StoreUrl& url) : url_(url.masked()), read_only_(onlyReadable(url.path)) {
    int flags = read_only_ ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
    const std::string name = read_only_ ? readOnlyName(url.path, flags) : url.path;
    const int rc = sqlite3_open_v2(name.c_str(), &db_, flags, nullptr);
    if (rc != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
      sqlite3_close(db_);
      db_ = nullptr;
      throw StoreError(Kind::kIo, url_ + ": cannot open the database file: " + why);
    }
    sqlite3_busy_timeout(db_, kBusyTimeoutMs);
    exec("PRAGMA foreign_keys = ON");
    // A file that is not SQLite fails here ("file is not a database").
    try {
      // Read-only: WAL needs a writable -shm beside the file, so the journal mode is left as the file has it.
      if (read_only_)
        exec("SELECT COUNT(*) FROM sqlite_master");
      else
        switchToWal();
    } catch (const StoreError& e) {
      sqlite3_close(db_);
      db_ = nullptr;
      throw StoreError(Kind::kForeignSchema, e.what());
    }
    exec("PRAGMA synchronous = NORMAL");
  }
  ~SqliteConnection() override { sqlite3_close(db_); }

  // The journal mode changes under an exclusive lock. While another process opening the same new store holds
  // the write lock (its migration), SQLite answers SQLITE_BUSY at once instead of calling the busy handler (a
  // reader that wants to upgrade could deadlock), so the switch is retried here within the busy timeout.
  void switchToWal() {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(kBusyTimeoutMs);
    for (;;) {
      const int rc = sqlite3_exec(db_, "PRAGMA journal_mode = WAL", nullptr, nullptr, nullptr);
      if (rc == SQLITE_OK) return;
      if ((rc & 0xFF) != SQLITE_BUSY || std::chrono::steady_clock::now() > give_up)
        throw StoreError(Kind::kQuery, url_ + ": " + sqlite3_errmsg(db_));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  Dialect dialect() const override { return Dialect::kSqlite; }
  bool readOnly() const override { return read_only_; }
  std::string maskedUrl() const override { return url_; }
  void exec(const std::string& sql) override {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string why = err ? err : sqlite3_errmsg(db_);
      sqlite3_free(err);
      throw StoreError(Kind::kQuery, url_ + ": " + why);
    }
  }
  std::unique_ptr<SqlStatement> prepare(const std::string& sql) override {
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), static_cast<int>(sql.size()), &stmt, nullptr) != SQLITE_OK)
      throw StoreError(Kind::kQuery, url_ + ": cannot prepare a statement: " + sqlite3_errmsg(db_));
    return std::make_unique<SqliteStatement>(db_, stmt, url_);
  }
  std::vector<std::string> tableNames() override {
    auto s = prepare("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'");
    s->execute();
    std::vector<std::string> names;
    while (s->next()) names.push_back(s->getText(0));
    return names;
  }
  std::size_t maxRowsPerInsert(std::size_t columns) const override {
    // A reused one-row statement inside one transaction is as fast as multi-row in SQLite;
    // a few rows per statement still halve the per-call overhead.
    return std::max<std::size_t>(1, std::min<std::size_t>(32, 999 / columns));
  }

 private:
  std::string url_;
  bool read_only_ = false;
  sqlite3* db_ = nullptr;
};

}  // namespace

std::unique_ptr<SqlConnection> openSqliteConnection(const StoreUrl& url) {
  return std::make_unique<SqliteConnection>(url);
}

}  // namespace aramis::storage
