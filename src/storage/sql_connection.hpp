#pragma once
// Internal: the small prepared-statement interface the generic SqlStore is
// written against, implemented on the SQLite and the MariaDB Connector/C APIs.
// Parameters and columns are 0-based. Errors are StoreError.
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "aramis/storage/store_error.hpp"

namespace aramis::storage {

enum class Dialect { kSqlite, kMysql };

class SqlStatement {
 public:
  virtual ~SqlStatement() = default;
  SqlStatement() = default;
  SqlStatement(const SqlStatement&) = delete;
  SqlStatement& operator=(const SqlStatement&) = delete;

  virtual void bindNull(int index) = 0;
  virtual void bindInt(int index, std::int64_t value) = 0;
  virtual void bindDouble(int index, double value) = 0;
  virtual void bindText(int index, const std::string& value) = 0;
  // Runs the statement with the bound parameters (results, if any, are then read with next()).
  virtual void execute() = 0;
  // Advances to the next result row; false after the last.
  virtual bool next() = 0;
  virtual bool isNull(int column) = 0;
  virtual std::int64_t getInt(int column) = 0;
  virtual double getDouble(int column) = 0;
  virtual std::string getText(int column) = 0;
  virtual std::int64_t lastInsertId() = 0;
  virtual std::int64_t affectedRows() = 0;
};

// One column of a columnar bulk execution: `rows` values in ints or doubles, optional NULL flags.
struct BulkColumn {
  const std::int64_t* ints = nullptr;
  const double* doubles = nullptr;
  const char* null_flags = nullptr;  // non-zero: the value of that row is NULL
};

class SqlConnection {
 public:
  virtual ~SqlConnection() = default;
  SqlConnection() = default;
  SqlConnection(const SqlConnection&) = delete;
  SqlConnection& operator=(const SqlConnection&) = delete;

  virtual Dialect dialect() const = 0;
  // Opened read-only (a SQLite file or folder without write permission): reads work, writes fail.
  virtual bool readOnly() const { return false; }
  virtual std::string maskedUrl() const = 0;
  // One statement without parameters (DDL, BEGIN/COMMIT).
  virtual void exec(const std::string& sql) = 0;
  virtual std::unique_ptr<SqlStatement> prepare(const std::string& sql) = 0;
  virtual std::vector<std::string> tableNames() = 0;
  // Most rows one multi-row INSERT should carry (placeholder limits, packet size).
  virtual std::size_t maxRowsPerInsert(std::size_t columns) const = 0;
  // Runs the one-row statement `sql` once per row of the columns in one round trip (MariaDB
  // bulk execution, array binding). False, doing nothing, where the back end has no such path.
  virtual bool bulkExecute(const std::string& /*sql*/, const std::vector<BulkColumn>& /*columns*/,
                           std::size_t /*rows*/) {
    return false;
  }

  void begin() { exec(dialect() == Dialect::kSqlite ? "BEGIN IMMEDIATE" : "START TRANSACTION"); }
  void commit() { exec("COMMIT"); }
  void rollbackQuietly() noexcept;
};

// Runs fn inside one transaction: commit on return, rollback on any exception (rethrown).
template <class Fn>
auto inTransaction(SqlConnection& c, Fn&& fn) {
  c.begin();
  try {
    if constexpr (std::is_void_v<decltype(fn())>) {
      fn();
      c.commit();
    } else {
      auto result = fn();
      c.commit();
      return result;
    }
  } catch (...) {
    c.rollbackQuietly();
    throw;
  }
}

struct StoreUrl;
std::unique_ptr<SqlConnection> openSqliteConnection(const StoreUrl& url);
std::unique_ptr<SqlConnection> openMysqlConnection(const StoreUrl& url);

}  // namespace aramis::storage
