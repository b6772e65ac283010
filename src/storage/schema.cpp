#include "schema.hpp"

#include <algorithm>
#include <chrono>

#include "aramis/storage/store.hpp"

namespace aramis::storage {

namespace {

using Kind = StoreError::Kind;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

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
      std::string s = trim(code.substr(start, i - start));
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

int migrate(SqlConnection& c) {
  const std::vector<Migration>& all = migrations(c.dialect());
  const int latest = all.back().version;
  const std::vector<std::string> tables = c.tableNames();
  const bool versioned = std::find(tables.begin(), tables.end(), "schema_version") != tables.end();
  if (!versioned && !tables.empty()) {
    std::string names;
    for (std::size_t i = 0; i < tables.size() && i < 5; ++i) names += (i ? ", " : "") + tables[i];
    if (tables.size() > 5) names += ", ...";
    throw StoreError(Kind::kForeignSchema, c.maskedUrl() + ": not an ARAMIS store: it holds tables (" + names +
                                               ") but no schema_version table; use an empty database or file");
  }
  int current = 0;
  if (versioned) {
    auto s = c.prepare("SELECT MAX(version) FROM schema_version");
    s->execute();
    if (s->next() && !s->isNull(0)) current = static_cast<int>(s->getInt(0));
  }
  if (current > latest)
    throw StoreError(Kind::kSchemaVersion, c.maskedUrl() + ": the store has schema version " + std::to_string(current) +
                                               ", newer than this ARAMIS knows (up to " + std::to_string(latest) +
                                               "); use a newer ARAMIS");
  for (const Migration& m : all) {
    if (m.version <= current) continue;
    try {
      inTransaction(c, [&] {
        for (const std::string& statement : splitStatements(m.sql)) c.exec(statement);
        auto s = c.prepare("INSERT INTO schema_version (version, applied_at) VALUES (?, ?)");
        s->bindInt(0, m.version);
        s->bindDouble(1, unixNow());
        s->execute();
      });
    } catch (const StoreError& e) {
      throw StoreError(e.kind(), std::string("applying ") + m.file + ": " + e.what());
    }
    current = m.version;
  }
  return current;
}

}  // namespace aramis::storage
