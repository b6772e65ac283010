// URL parsing and masking, and the connection failures of each back end: bad
// credentials, an unreachable server, a missing database, a file that is not
// SQLite. Every message names the store with the password masked.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "aramis/storage/store.hpp"
#include "store_backends.hpp"

using namespace aramis;
using namespace aramis::storage;

namespace {

StoreError::Kind openError(const std::string& url, std::string& message) {
  try {
    openStore(url);
  } catch (const StoreError& e) {
    message = e.what();
    return e.kind();
  }
  ADD_FAILURE() << "opened " << maskUrl(url);
  return StoreError::Kind::kQuery;
}

std::string mariadbUrl(const std::string& user, const std::string& password, const std::string& database) {
  return "mysql://" + user + ":" + password + "@127.0.0.1:" + test::mariadbValue("ARAMIS_TEST_MARIADB_PORT") + "/" +
         database;
}

// A loopback port nothing listens on: bound, never listened, then closed.
unsigned deadPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) { ::setenv(name, value.c_str(), 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
};

}  // namespace

TEST(StoreUrl, ParsesBothFormsAndMasksPasswords) {
  const StoreUrl s = StoreUrl::parse("sqlite:/tmp/kb.db");
  EXPECT_EQ(s.backend, StoreUrl::Backend::kSqlite);
  EXPECT_EQ(s.path, "/tmp/kb.db");
  const StoreUrl m = StoreUrl::parse("mysql://surgeon:s%40cr:t@db.example:3307/aramis");
  EXPECT_EQ(m.backend, StoreUrl::Backend::kMysql);
  EXPECT_EQ(m.user, "surgeon");
  EXPECT_EQ(m.password, "s@cr:t");
  EXPECT_EQ(m.host, "db.example");
  EXPECT_EQ(m.port, 3307U);
  EXPECT_EQ(m.database, "aramis");
  EXPECT_EQ(m.masked(), "mysql://surgeon:***@db.example:3307/aramis");
  EXPECT_EQ(maskUrl("mysql://u:hunter2@h/db"), "mysql://u:***@h/db");
  const StoreUrl d = StoreUrl::parse("mysql://u@h/db");
  EXPECT_EQ(d.port, 3306U);
}

TEST(StoreUrl, PasswordFromTheEnvironmentIsUsedAndMasked) {
  ScopedEnv env("ARAMIS_DB_PASSWORD", "from-env");
  const StoreUrl m = StoreUrl::parse("mysql://u@h:1/db");
  EXPECT_TRUE(m.has_password);
  EXPECT_EQ(m.password, "from-env");
  EXPECT_EQ(m.masked().find("from-env"), std::string::npos);
  EXPECT_EQ(StoreUrl::parse("mysql://u:inurl@h:1/db").password, "inurl");  // the URL wins
}

TEST(StoreUrl, MalformedUrlsAreRefusedWithoutTheirPassword) {
  for (const std::string bad :
       {"postgres://u:pw1@h/db", "sqlite:", "mysql://h/db", "mysql://u:pw1@h", "mysql://u:pw1@h:0/db",
        "mysql://u:pw1@h:99999/db", "mysql://u:pw1@h:12x/db", "mysql://u:pw1@/db", "mysql://:pw1@h/db",
        "mysql://u:pw1@h/a/b", "mysql://u:p%zz@h/db"}) {
    std::string message;
    EXPECT_EQ(openError(bad, message), StoreError::Kind::kBadUrl) << bad;
    EXPECT_EQ(message.find("pw1"), std::string::npos) << message;
    EXPECT_NE(message.find("expected sqlite:PATH"), std::string::npos) << message;
  }
}

TEST(SqliteErrors, AFileThatIsNotSqliteIsForeign) {
  const auto path = std::filesystem::temp_directory_path() / ("aramis_notdb_" + std::to_string(getpid()));
  std::ofstream(path) << "t,track,x\nthis is a CSV file, not a database, and it is long enough to have a header page\n";
  std::string message;
  EXPECT_EQ(openError("sqlite:" + path.string(), message), StoreError::Kind::kForeignSchema);
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  std::filesystem::remove(path);
}

TEST(SqliteErrors, AnUnwritableDirectoryIsAnIoError) {
  std::string message;
  EXPECT_EQ(openError("sqlite:/nonexistent-dir/sub/kb.db", message), StoreError::Kind::kIo);
  EXPECT_NE(message.find("/nonexistent-dir/sub/kb.db"), std::string::npos) << message;
}

TEST(MariadbErrors, BadCredentialsAreReportedWithoutThePassword) {
  std::string message;
  EXPECT_EQ(openError(mariadbUrl("aramis_test", "wrong-pass-1234", "aramis_test"), message),
            StoreError::Kind::kBadCredentials);
  EXPECT_NE(message.find("bad credentials"), std::string::npos) << message;
  EXPECT_EQ(message.find("wrong-pass-1234"), std::string::npos) << message;
  EXPECT_EQ(openError(mariadbUrl("nobody", "x-secret-x", "aramis_test"), message), StoreError::Kind::kBadCredentials);
  EXPECT_EQ(message.find("x-secret-x"), std::string::npos) << message;
}

TEST(MariadbErrors, AnUnreachableServerIsReportedQuickly) {
  std::string message;
  const std::string url = "mysql://u:secret-77@127.0.0.1:" + std::to_string(deadPort()) + "/db";
  EXPECT_EQ(openError(url, message), StoreError::Kind::kUnreachable);
  EXPECT_NE(message.find("unreachable"), std::string::npos) << message;
  EXPECT_EQ(message.find("secret-77"), std::string::npos) << message;
}

TEST(MariadbErrors, AMissingDatabaseIsNotFound) {
  std::string message;
  EXPECT_EQ(
      openError(mariadbUrl("aramis_test", test::mariadbValue("ARAMIS_TEST_MARIADB_PASSWORD"), "aramis_tnone"), message),
      StoreError::Kind::kNotFound);
  EXPECT_NE(message.find("aramis_tnone"), std::string::npos) << message;
}

TEST(MariadbErrors, ThePasswordMayComeFromTheEnvironment) {
  test::MariadbBackend db;
  ScopedEnv env("ARAMIS_DB_PASSWORD", test::mariadbValue("ARAMIS_TEST_MARIADB_PASSWORD"));
  const std::string url =
      "mysql://aramis_test@127.0.0.1:" + test::mariadbValue("ARAMIS_TEST_MARIADB_PORT") + "/" + db.database;
  auto store = openStore(url);
  EXPECT_EQ(store->schemaVersion(), latestSchemaVersion());
  EXPECT_EQ(store->url().find(test::mariadbValue("ARAMIS_TEST_MARIADB_PASSWORD")), std::string::npos);
}
