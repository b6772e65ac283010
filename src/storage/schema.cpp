#include "schema.hpp"

#include <algorithm>
#include <chrono>

#include "aramis/io/text.hpp"
#include "aramis/storage/store.hpp"

namespace aramis::storage {

namespace {

using Kind = StoreError::Kind;

}  // namespace

double unixNow() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

std::vector<std::string> splitStatements(const std::string& sql) {
  std::string code;
  std::size_t pos = 0;
  while (pos < sql.size()) {
    std::size_t end = sql.find('\n', pos);
    if (end == std::string::npos) end = sql.size();
    std::string line = sql.substr(pos, end - pos);
    const auto comment = line.find("--");
    if (comment != std::string::npos) line.resize(comment);
    code += line;
    code += '\n';
    pos = end + 1;
  }
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= code.size(); ++i) {
    if (i == code.size() || code[i] == ';') {
      std::string s = io::trimmed(code.substr(start, i - start));
      if (!s.empty()) out.push_back(std::move(s));
      start = i + 1;
    }
  }
  return out;
}

int latestSchemaVersion() {
  // Both dialects carry the same versions (checked by the build and the tests).
  return migrations(Dialect::kSqlite).back().version;
}

namespace {

int currentVersion(SqlConnection& c) {
  const std::vector<std::string> tables = c.tableNames();
  const bool versioned = std::find(tables.begin(), tables.end(), "schema_version") != tables.end();
  if (!versioned && !tables.empty()) {
    std::string names;
    for (std::size_t i = 0; i < tables.size() && i < 5; ++i) names += (i ? ", " : "") + tables[i];
    if (tables.size() > 5) names += ", ...";
    throw StoreError(Kind::kForeignSchema, c.maskedUrl() + ": not an ARAMIS store: it holds tables (" + names +
                                               ") but no schema_version table; use an empty database or file");
  }
  if (!versioned) return 0;
  auto s = c.prepare("SELECT MAX(version) FROM schema_version");
  s->execute();
  return s->next() && !s->isNull(0) ? static_cast<int>(s->getInt(0)) : 0;
}

void applyMigration(SqlConnection& c, const Migration& m) {
  for (const std::string& statement : splitStatements(m.sql)) c.exec(statement);
  auto s = c.prepare("INSERT INTO schema_version (version, applied_at) VALUES (?, ?)");
  s->bindInt(0, m.version);
  s->bindDouble(1, unixNow());
  s->execute();
}

// Reads the version and applies what is missing; the caller holds the schema lock. `own_transactions`: each
// migration in its own transaction (MariaDB, where DDL commits anyway); otherwise the caller's transaction
// covers them all (SQLite, whose DDL is transactional).
int migrateLocked(SqlConnection& c, bool own_transactions) {
  const std::vector<Migration>& all = migrations(c.dialect());
  const int latest = all.back().version;
  int current = currentVersion(c);
  if (current > latest)
    throw StoreError(Kind::kSchemaVersion, c.maskedUrl() + ": the store has schema version " + std::to_string(current) +
                                               ", newer than this ARAMIS knows (up to " + std::to_string(latest) +
                                               "); use a newer ARAMIS");
  for (const Migration& m : all) {
    if (m.version <= current) continue;
    try {
      if (own_transactions)
        inTransaction(c, [&] { applyMigration(c, m); });
      else
        applyMigration(c, m);
    } catch (const StoreError& e) {
      throw StoreError(e.kind(), std::string("applying ") + m.file + ": " + e.what());
    }
    current = m.version;
  }
  return current;
}

// MariaDB: a named server lock held while the version is read and the migrations run, so that two processes
// opening a new store one after the other see one schema, never "table already exists".
class MysqlSchemaLock {
 public:
  explicit MysqlSchemaLock(SqlConnection& c) : c_(c) {
    auto s = c_.prepare("SELECT GET_LOCK('aramis_schema_migration', 60)");
    s->execute();
    if (!s->next() || s->isNull(0) || s->getInt(0) != 1)
      throw StoreError(Kind::kIo, c_.maskedUrl() + ": another process held the schema lock for 60 s");
  }
  ~MysqlSchemaLock() {
    try {
      auto s = c_.prepare("SELECT RELEASE_LOCK('aramis_schema_migration')");
      s->execute();
      while (s->next()) {
      }
    } catch (const StoreError&) {  // the connection is gone: the server releases the lock with it
    }
  }
  MysqlSchemaLock(const MysqlSchemaLock&) = delete;
  MysqlSchemaLock& operator=(const MysqlSchemaLock&) = delete;

 private:
  SqlConnection& c_;
};

}  // namespace

int migrate(SqlConnection& c) {
  if (c.readOnly()) {
    const int current = currentVersion(c);
    const int latest = migrations(c.dialect()).back().version;
    if (current != latest)
      throw StoreError(Kind::kSchemaVersion, c.maskedUrl() + ": the store is read-only and has schema version " +
                                                 std::to_string(current) + ", this ARAMIS needs " +
                                                 std::to_string(latest) + "; open it once with write permission");
    return current;
  }
  if (c.dialect() == Dialect::kSqlite) {
    // BEGIN IMMEDIATE takes the write lock before the version is read (the busy timeout waits for another
    // process's migration), and every migration commits together with its version row.
    return inTransaction(c, [&] { return migrateLocked(c, false); });
  }
  const MysqlSchemaLock lock(c);
  return migrateLocked(c, true);
}

}  // namespace aramis::storage
