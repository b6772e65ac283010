#pragma once
// Internal: the schema migrations of sql/<dialect>/NNN_*.sql (embedded by the
// build, see sources.cmake) and the runner that brings a store up to date.
#include <vector>

#include "sql_connection.hpp"

namespace aramis::storage {

struct Migration {
  int version;
  const char* file;  // e.g. "sql/sqlite/001_initial.sql", for messages
  const char* sql;
};

// Ascending by version, 1, 2, 3, ... (the build checks there is no gap).
const std::vector<Migration>& migrations(Dialect dialect);

// Refuses a foreign or newer store (StoreError kForeignSchema / kSchemaVersion),
// applies the missing migrations, returns the store's schema version.
int migrate(SqlConnection& connection);

// Statements of one migration file: '--' comments dropped, split at ';'.
std::vector<std::string> splitStatements(const std::string& sql);

// Seconds since the Unix epoch (the store's time stamps of sessions, trajectories and migrations).
double unixNow();

}  // namespace aramis::storage
