// aramis-cli db against both back ends (docs/storage.md "aramis-cli db"): a hand-written CSV
// comes back from export with the same numbers to 6 significant digits
// (compared by an independent parse of both files), malformed files import
// nothing (checked with raw SQL), and store errors map to their exit codes
// without ever printing the password.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "aramis/io/csv.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/storage/store.hpp"
#include "cli_runner.hpp"
#include "store_backends.hpp"
#include "test_support.hpp"

using namespace aramis;
using aramis::test::runCli;

namespace {

std::filesystem::path tempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("aramis_dbcli_" + std::to_string(getpid()) + "_" + std::to_string(test::uniqueNumber()) + "_" + name);
}

const char* const kHeader = "t,track,x,y,z,qw,qx,qy,qz,grip,fx,fy,fz\n";

// Rows sorted by t, then track (as writers must emit them), numbers with 17 digits.
std::string randomCsv(test::Random& rnd, int rows) {
  std::string text = kHeader;
  double t = rnd.uniform(-1.0, 1.0);
  char line[512];
  for (int i = 0; i < rows; ++i) {
    t += rnd.uniform(1e-4, 1e-2);
    const int track = 1 + i % 4;
    const auto q = rnd.rotation();
    std::snprintf(line, sizeof line, "%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g,%.17g,%.17g\n", t,
                  track, rnd.uniform(-900, 900), rnd.uniform(-900, 900), rnd.uniform(0, 900), q.w(), q.x(), q.y(),
                  q.z(), i % 3 == 0 ? 1 : 0, rnd.uniform(-5, 5), rnd.uniform(-5, 5), rnd.uniform(-5, 5));
    text += line;
  }
  return text;
}

void writeText(const std::filesystem::path& file, const std::string& text) { std::ofstream(file) << text; }

nlohmann::json stdoutJson(const test::CliRun& run) {
  const auto j = nlohmann::json::parse(run.out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << run.out;
  return j;
}

template <class Backend>
class DbCli : public ::testing::Test {
 protected:
  Backend backend;
};
using Backends = ::testing::Types<test::SqliteBackend, test::MariadbBackend>;
TYPED_TEST_SUITE(DbCli, Backends, test::BackendNames);

}  // namespace

TYPED_TEST(DbCli, ImportExportReproducesTheNumbersTo6SignificantDigits) {
  test::Random rnd(501);
  for (int round = 0; round < 3; ++round) {
    const auto in = tempFile("in.csv"), out = tempFile("out.csv");
    writeText(in, randomCsv(rnd, 50 + 400 * round));
    const auto imported = runCli("db import --db '" + this->backend.url() + "' " + in.string() + " --name demo");
    ASSERT_EQ(imported.code, 0) << test::cliStderr();
    const nlohmann::json j = stdoutJson(imported);
    EXPECT_EQ(j["rows"], 50 + 400 * round);
    const auto exported = runCli("db export --db '" + this->backend.url() + "' --trajectory " +
                                 std::to_string(j["trajectory"].get<long long>()) + " --out " + out.string());
    ASSERT_EQ(exported.code, 0) << test::cliStderr();
    const auto a = io::readNumericCsv(in, io::trajectoryHeader());
    const auto b = io::readNumericCsv(out, io::trajectoryHeader());
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t r = 0; r < a.size(); ++r)
      for (std::size_t c = 0; c < a[r].values.size(); ++c) {
        const double x = a[r].values[c], y = b[r].values[c];
        ASSERT_LE(std::abs(x - y), 5e-6 * std::abs(x) + 1e-300) << "row " << r << " column " << c;
      }
    std::filesystem::remove(in);
    std::filesystem::remove(out);
  }
}

TYPED_TEST(DbCli, MalformedCsvExits2AndImportsNothing) {
  { storage::openStore(this->backend.url()); }  // the schema exists, the tables are empty
  const std::string good = "0.1,1,1,2,3,1,0,0,0,0,0,0,0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {good + "0.2,1,1,2,3,1,0,0,0\n", "columns"},
      {good + "0.2,1,1,2,3,1,0,0,0,0,0,0,0,7\n", "columns"},
      {good + "0.2,1,nan,2,3,1,0,0,0,0,0,0,0\n", "x"},
      {good + "0.2,1,1,2,3,1,0,0,0,0,inf,0,0\n", "fx"},
      {good + "0.05,1,1,2,3,1,0,0,0,0,0,0,0\n", "does not increase"},
      {good + "0.2,1,1,2,3,1.1,0,0,0,0,0,0,0\n", "quaternion"},
      {good + "0.2,1,1,2,3,1,0,0,0,abc,0,0,0\n", "grip"},
  };
  for (const auto& [body, word] : cases) {
    const auto file = tempFile("bad.csv");
    writeText(file, kHeader + body);
    const auto run = runCli("db import --db '" + this->backend.url() + "' " + file.string());
    EXPECT_EQ(run.code, 2) << body;
    const std::string err = test::cliStderr();
    EXPECT_NE(err.find(file.string() + ":3"), std::string::npos) << err;
    EXPECT_NE(err.find(word), std::string::npos) << err;
    EXPECT_NE(err.find("nothing imported"), std::string::npos) << err;
    std::filesystem::remove(file);
  }
  EXPECT_EQ(this->backend.scalar("SELECT COUNT(*) FROM trajectories"), 0);
  EXPECT_EQ(this->backend.scalar("SELECT COUNT(*) FROM trajectory_rows"), 0);
}

TYPED_TEST(DbCli, ListingsAreOneJsonObject) {
  test::Random rnd(502);
  const auto in = tempFile("knot.csv");
  writeText(in, randomCsv(rnd, 40));
  ASSERT_EQ(runCli("db import --db '" + this->backend.url() + "' " + in.string()).code, 0) << test::cliStderr();
  const auto t = runCli("db list --db '" + this->backend.url() + "' trajectories");
  ASSERT_EQ(t.code, 0) << test::cliStderr();
  const nlohmann::json j = stdoutJson(t);
  ASSERT_EQ(j["trajectories"].size(), 1U);
  EXPECT_EQ(j["trajectories"][0]["name"], in.stem().string());
  EXPECT_EQ(j["trajectories"][0]["rows"], 40);
  for (const std::string what : {"sessions", "knowledge", "plans"}) {
    const auto run = runCli("db list --db '" + this->backend.url() + "' " + what);
    ASSERT_EQ(run.code, 0) << what << test::cliStderr();
    EXPECT_TRUE(stdoutJson(run)[what].is_array());
  }
  EXPECT_EQ(runCli("db list --db '" + this->backend.url() + "' patients").code, 2);
  EXPECT_EQ(
      runCli("db export --db '" + this->backend.url() + "' --trajectory 999 --out " + tempFile("x").string()).code, 2);
  std::filesystem::remove(in);
}

TYPED_TEST(DbCli, RecordBenchStoresEverySample) {
  const auto run = runCli("db record-bench --db '" + this->backend.url() + "' --rate 500 --tracks 3 --seconds 1");
  ASSERT_EQ(run.code, 0) << test::cliStderr();
  const nlohmann::json j = stdoutJson(run);
  EXPECT_EQ(j["generated"], 1500);
  EXPECT_EQ(j["stored"], 1500);
  EXPECT_EQ(j["lost"], 0);
  EXPECT_EQ(j["reconnects"], 0);
  EXPECT_TRUE(j.contains("max_queue"));
  EXPECT_EQ(this->backend.scalar("SELECT COUNT(*) FROM samples WHERE session_id = " +
                                 std::to_string(j["session"].get<long long>())),
            1500);
  // The key order of docs/storage.md "aramis-cli db".
  const std::vector<std::string> keys = {"generated", "stored", "lost", "max_queue", "reconnects"};
  for (std::size_t k = 1; k < keys.size(); ++k)
    EXPECT_LT(run.out.find("\"" + keys[k - 1] + "\""), run.out.find("\"" + keys[k] + "\"")) << run.out;
}

TYPED_TEST(DbCli, ANewerSchemaExits2) {
  { storage::openStore(this->backend.url()); }
  this->backend.exec("INSERT INTO schema_version (version, applied_at) VALUES (" +
                     std::to_string(storage::latestSchemaVersion() + 1) + ", 0)");
  EXPECT_EQ(runCli("db list --db '" + this->backend.url() + "' trajectories").code, 2);
  EXPECT_NE(test::cliStderr().find("newer than this ARAMIS"), std::string::npos) << test::cliStderr();
}

TEST(DbCliErrors, BadCredentialsExit2AndUnreachableExit5WithoutThePassword) {
  const std::string port = test::mariadbValue("ARAMIS_TEST_MARIADB_PORT");
  auto run = runCli("db list --db 'mysql://aramis_test:Wr0ngPassw0rd@127.0.0.1:" + port + "/aramis_test' sessions");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(test::cliStderr().find("bad credentials"), std::string::npos) << test::cliStderr();
  EXPECT_EQ(test::cliStderr().find("Wr0ngPassw0rd"), std::string::npos) << test::cliStderr();
  // Port 9 on loopback (discard) has no server in the test environment.
  run = runCli("db record-bench --db 'mysql://u:Sekr1t@127.0.0.1:9/x' --rate 10 --tracks 1 --seconds 1");
  EXPECT_EQ(run.code, 5);
  EXPECT_NE(test::cliStderr().find("unreachable"), std::string::npos) << test::cliStderr();
  EXPECT_EQ(test::cliStderr().find("Sekr1t"), std::string::npos) << test::cliStderr();
  EXPECT_EQ(runCli("db list --db 'oracle://u:p@h/x' sessions").code, 2);
  EXPECT_EQ(runCli("db import --db sqlite:/tmp/x.db").code, 2);
  EXPECT_EQ(runCli("db frobnicate --db sqlite:/tmp/x.db").code, 2);
  EXPECT_EQ(runCli("db --help").code, 0);
}
