#pragma once
// The two back ends of the storage test suite. Each hands out fresh, empty
// stores by URL and runs raw SQL beside the Store API (to check what is in the
// database independently of the code under test, and to forge foreign or newer
// schemas). MariaDB comes from the ctest fixture (mariadb_server.sh); without
// its env file the MariaDB tests fail, they never skip.
#include <mysql.h>
#include <sqlite3.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#ifndef ARAMIS_TEST_MARIADB_ENV
#error "ARAMIS_TEST_MARIADB_ENV must name the fixture's env file"
#endif

namespace aramis::test {

inline int uniqueNumber() {
  static std::atomic<int> n{0};
  return ++n;
}

// KEY=VALUE lines of the fixture's env file.
inline const std::map<std::string, std::string>& mariadbEnv() {
  static const std::map<std::string, std::string> env = [] {
    std::map<std::string, std::string> m;
    std::ifstream in(ARAMIS_TEST_MARIADB_ENV);
    if (!in)
      throw std::runtime_error(std::string("the MariaDB fixture is not running: no ") + ARAMIS_TEST_MARIADB_ENV +
                               " (run the suite with ctest, which starts it)");
    std::string line;
    while (std::getline(in, line)) {
      const auto eq = line.find('=');
      if (eq != std::string::npos) m[line.substr(0, eq)] = line.substr(eq + 1);
    }
    return m;
  }();
  return env;
}
inline std::string mariadbValue(const std::string& key) {
  const auto& env = mariadbEnv();
  const auto it = env.find(key);
  if (it == env.end()) throw std::runtime_error("the MariaDB fixture env file lacks " + key);
  return it->second;
}

// Raw SQL on a MariaDB database of the fixture (empty name: no default database).
class MariadbRaw {
 public:
  explicit MariadbRaw(const std::string& database = "") {
    db_ = mysql_init(nullptr);
    const unsigned port = static_cast<unsigned>(std::stoul(mariadbValue("ARAMIS_TEST_MARIADB_PORT")));
    if (!mysql_real_connect(db_, "127.0.0.1", mariadbValue("ARAMIS_TEST_MARIADB_USER").c_str(),
                            mariadbValue("ARAMIS_TEST_MARIADB_PASSWORD").c_str(),
                            database.empty() ? nullptr : database.c_str(), port, nullptr, 0))
      throw std::runtime_error(std::string("test connection to MariaDB failed: ") + mysql_error(db_));
  }
  ~MariadbRaw() { mysql_close(db_); }
  MariadbRaw(const MariadbRaw&) = delete;
  MariadbRaw& operator=(const MariadbRaw&) = delete;
  void exec(const std::string& sql) {
    if (mysql_query(db_, sql.c_str())) throw std::runtime_error("test SQL failed: " + sql + ": " + mysql_error(db_));
    if (MYSQL_RES* r = mysql_store_result(db_)) mysql_free_result(r);
  }
  long long scalar(const std::string& sql) {
    if (mysql_query(db_, sql.c_str())) throw std::runtime_error("test SQL failed: " + sql + ": " + mysql_error(db_));
    MYSQL_RES* r = mysql_store_result(db_);
    MYSQL_ROW row = r ? mysql_fetch_row(r) : nullptr;
    const long long v = row && row[0] ? std::stoll(row[0]) : -1;
    if (r) mysql_free_result(r);
    return v;
  }

 private:
  MYSQL* db_ = nullptr;
};

// Raw SQL on an SQLite file.
class SqliteRaw {
 public:
  explicit SqliteRaw(const std::string& path) {
    if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) throw std::runtime_error("test sqlite open failed");
  }
  ~SqliteRaw() { sqlite3_close(db_); }
  SqliteRaw(const SqliteRaw&) = delete;
  SqliteRaw& operator=(const SqliteRaw&) = delete;
  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string why = err ? err : "?";
      sqlite3_free(err);
      throw std::runtime_error("test SQL failed: " + sql + ": " + why);
    }
  }
  long long scalar(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK)
      throw std::runtime_error("test SQL failed: " + sql + ": " + sqlite3_errmsg(db_));
    const long long v = sqlite3_step(s) == SQLITE_ROW ? sqlite3_column_int64(s, 0) : -1;
    sqlite3_finalize(s);
    return v;
  }

 private:
  sqlite3* db_ = nullptr;
};

struct SqliteBackend {
  static constexpr const char* kName = "sqlite";
  std::string path;
  SqliteBackend() {
    path = (std::filesystem::temp_directory_path() /
            ("aramis_store_" + std::to_string(getpid()) + "_" + std::to_string(uniqueNumber()) + ".db"))
               .string();
    dropFiles();
  }
  ~SqliteBackend() { dropFiles(); }
  SqliteBackend(const SqliteBackend&) = delete;
  SqliteBackend& operator=(const SqliteBackend&) = delete;
  std::string url() const { return "sqlite:" + path; }
  void exec(const std::string& sql) { SqliteRaw(path).exec(sql); }
  long long scalar(const std::string& sql) { return SqliteRaw(path).scalar(sql); }

 private:
  void dropFiles() {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(path + suffix);
  }
};

struct MariadbBackend {
  static constexpr const char* kName = "mariadb";
  std::string database;
  MariadbBackend() {
    database = "aramis_t" + std::to_string(getpid()) + "_" + std::to_string(uniqueNumber());
    MariadbRaw admin;
    admin.exec("DROP DATABASE IF EXISTS " + database);
    admin.exec("CREATE DATABASE " + database + " CHARACTER SET utf8mb4");
  }
  ~MariadbBackend() {
    try {
      MariadbRaw admin;
      admin.exec("DROP DATABASE IF EXISTS " + database);
    } catch (...) {  // NOLINT(bugprone-empty-catch): a server killed by a test leaves the database behind
    }
  }
  MariadbBackend(const MariadbBackend&) = delete;
  MariadbBackend& operator=(const MariadbBackend&) = delete;
  // With the password in the URL (the ARAMIS_DB_PASSWORD path has its own tests).
  std::string url() const {
    return "mysql://" + mariadbValue("ARAMIS_TEST_MARIADB_USER") + ":" + mariadbValue("ARAMIS_TEST_MARIADB_PASSWORD") +
           "@127.0.0.1:" + mariadbValue("ARAMIS_TEST_MARIADB_PORT") + "/" + database;
  }
  void exec(const std::string& sql) { MariadbRaw(database).exec(sql); }
  long long scalar(const std::string& sql) { return MariadbRaw(database).scalar(sql); }
};

// Names the typed tests' instances after the back end (StoreSuite/sqlite, StoreSuite/mariadb).
struct BackendNames {
  template <class T>
  static std::string GetName(int) {
    return T::kName;
  }
};

}  // namespace aramis::test
