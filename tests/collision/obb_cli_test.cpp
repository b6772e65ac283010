// aramis-cli obb (docs/cli.md "obb") on the real binary: the answers of the library for every pair family, the
// header and summary, and malformed input refused with file and line and nothing written.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "aramis/collision/obb.hpp"
#include "cli_runner.hpp"
#include "obb_reference.hpp"

using namespace aramis;
using namespace aramis::collision;

namespace {

using aramis::test::CliRun;
CliRun run(const std::string& args) { return aramis::test::runCli(args); }
std::string stderrText() { return aramis::test::cliStderr(); }

const char* kHeader = "ax,ay,az,aqw,aqx,aqy,aqz,ahx,ahy,ahz,bx,by,bz,bqw,bqx,bqy,bqz,bhx,bhy,bhz\n";

// A box as the CLI sees it: the quaternion of its axes printed to 17 digits and read back normalised.
std::string row(const Obb& b, Obb* as_read) {
  const kinematics::Quaternion q(b.axes);
  char line[512];
  std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", b.center.x(),
                b.center.y(), b.center.z(), q.w(), q.x(), q.y(), q.z(), b.half.x(), b.half.y(), b.half.z());
  *as_read = {b.center, q.normalized().toRotationMatrix(), b.half};
  return line;
}

class ObbCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() /
          ("aramis_obb_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
           std::to_string(getpid()));
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(dir / name) << text; }
  std::vector<std::string> lines(const std::string& name) const {
    std::ifstream in(dir / name);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }
  std::filesystem::path dir;
};

}  // namespace

TEST_F(ObbCli, AnswersEveryPairLikeTheLibrary) {
  test::PairGenerator gen(31);
  std::ostringstream csv;
  csv << "# random pairs of every family\n" << kHeader;
  std::vector<int> expected;
  for (int i = 0; i < 26000; ++i) {
    const test::BoxPair p = gen.next(static_cast<test::PairKind>(i % static_cast<int>(test::PairKind::Count)));
    Obb a, b;
    csv << row(p.a, &a) << "," << row(p.b, &b) << "\n";
    expected.push_back(intersects(a, b) ? 1 : 0);
  }
  write("pairs.csv", csv.str());
  const CliRun r = run("obb --in " + path("pairs.csv") + " --out " + path("hits.csv"));
  ASSERT_EQ(r.code, 0) << stderrText();
  int hits = 0;
  for (const int e : expected) hits += e;
  EXPECT_EQ(r.out, "{\"pairs\":26000,\"hits\":" + std::to_string(hits) + "}\n");
  const auto out = lines("hits.csv");
  ASSERT_EQ(out.size(), expected.size() + 1);
  EXPECT_EQ(out[0], "hit");
  for (std::size_t i = 0; i < expected.size(); ++i) ASSERT_EQ(out[i + 1], std::to_string(expected[i])) << "pair " << i;
}

TEST_F(ObbCli, ClosedBoxesTouchingCountsAndTheNeedleThroughAPlateInBothOrders) {
  std::ostringstream csv;
  csv << kHeader;
  csv << "0,0,0,1,0,0,0,1,1,1, 2,0,0,1,0,0,0,1,1,1\n";                                        // faces touch
  csv << "0,0,0,1,0,0,0,1,1,1, 2.001,0,0,1,0,0,0,1,1,1\n";                                    // 1 um apart
  csv << "0,0,0,1,0,0,0,1,1,1, 2,2,2,1,0,0,0,1,1,1\n";                                        // corners touch
  csv << "0,0,0,1,0,0,0,50,50,0, 1,2,0,0.9848077530122080,0.1736481776669303,0,0,0,0,30\n";   // needle, plate
  csv << "1,2,0,0.9848077530122080,0.1736481776669303,0,0,0,0,30, 0,0,0,1,0,0,0,50,50,0\n";   // plate, needle
  csv << "70,2,0,0.9848077530122080,0.1736481776669303,0,0,0,0,30, 0,0,0,1,0,0,0,50,50,0\n";  // beside it
  csv << "0,0,0,1,0,0,0,0,0,0, 0,0,0,1,0,0,0,0,0,0\n";                                        // two points in one place
  write("pairs.csv", csv.str());
  const CliRun r = run("obb --in " + path("pairs.csv") + " --out " + path("hits.csv"));
  ASSERT_EQ(r.code, 0) << stderrText();
  EXPECT_EQ(r.out, "{\"pairs\":7,\"hits\":5}\n");
  EXPECT_EQ(lines("hits.csv"), (std::vector<std::string>{"hit", "1", "0", "1", "1", "1", "0", "1"}));
  // A tolerance of 2 um counts the 1 um gap as touching.
  ASSERT_EQ(run("obb --in " + path("pairs.csv") + " --out " + path("hits.csv") + " --tolerance 0.002").code, 0);
  EXPECT_EQ(lines("hits.csv")[2], "1");
  EXPECT_EQ(run("obb --in " + path("pairs.csv") + " --out " + path("hits.csv") + " --tolerance -1").code, 2);
}

TEST_F(ObbCli, MalformedInputIsRefusedWithFileAndLineAndNothingIsWritten) {
  const std::string good = "0,0,0,1,0,0,0,1,1,1,2,0,0,1,0,0,0,1,1,1\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"ax,ay,az,aqw,aqx,aqy,aqz,ahx,ahy,ahz,bx,by,bz,bqw,bqx,bqy,bqz,bhx,bhy\n" + good, ":1:"},       // header
      {std::string(kHeader) + good + "0,0,0,1,0,0,0,1,1,1,2,0,0,1,0,0,0,1,1\n", ":3:"},                // columns
      {std::string(kHeader) + good + "0,0,0,1,0,0,0,1,1,1,2,0,0,1,0,0,0,1,1,x\n", ":3:"},              // non-number
      {std::string(kHeader) + "# c\n" + good + "0,0,0,1,0,0,0,1,1,1,nan,0,0,1,0,0,0,1,1,1\n", ":4:"},  // NaN
      {std::string(kHeader) + good + "0,0,0,1,0,0,0.1,1,1,1,2,0,0,1,0,0,0,1,1,1\n", ":3:"},            // quaternion
      {std::string(kHeader) + good + "0,0,0,1,0,0,0,1,1,1,2,0,0,1,0,0,0,1,-1,1\n", ":3:"},             // negative half
      {std::string(kHeader) + good + "0,0,0,1,0,0,0,1,1,1,2,0,0,1,0,0,0,1,1,inf\n", ":3:"},            // infinite
      {"", "empty"},
  };
  for (const auto& [text, where] : cases) {
    write("bad.csv", text);
    std::filesystem::remove(path("hits.csv"));
    const CliRun r = run("obb --in " + path("bad.csv") + " --out " + path("hits.csv"));
    EXPECT_EQ(r.code, 2) << text;
    const std::string err = stderrText();
    EXPECT_NE(err.find("bad.csv"), std::string::npos) << err;
    EXPECT_NE(err.find(where), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(path("hits.csv"))) << text;
    EXPECT_FALSE(std::filesystem::exists(path("hits.csv.tmp"))) << text;
  }
  // The quaternion error names the box and the tolerance; the half-extent error the column.
  write("bad.csv", std::string(kHeader) + "0,0,0,1,0,0,0.1,1,1,1,2,0,0,1,0,0,0,1,1,1\n");
  EXPECT_EQ(run("obb --in " + path("bad.csv") + " --out " + path("hits.csv")).code, 2);
  EXPECT_NE(stderrText().find("box A"), std::string::npos) << stderrText();
  write("bad.csv", std::string(kHeader) + "0,0,0,1,0,0,0,1,1,1,2,0,0,1,0,0,0,1,-1,1\n");
  EXPECT_EQ(run("obb --in " + path("bad.csv") + " --out " + path("hits.csv")).code, 2);
  EXPECT_NE(stderrText().find("bhy"), std::string::npos) << stderrText();
  // Missing options, a missing file, --help.
  EXPECT_EQ(run("obb --in " + path("bad.csv")).code, 2);
  EXPECT_EQ(run("obb --in " + path("nope.csv") + " --out " + path("hits.csv")).code, 2);
  const CliRun help = run("obb --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("usage: aramis-cli obb"), std::string::npos);
  // A header alone is zero pairs.
  write("empty.csv", std::string("# nothing\n") + kHeader);
  const CliRun none = run("obb --in " + path("empty.csv") + " --out " + path("hits.csv"));
  EXPECT_EQ(none.code, 0) << stderrText();
  EXPECT_EQ(none.out, "{\"pairs\":0,\"hits\":0}\n");
  EXPECT_EQ(lines("hits.csv"), std::vector<std::string>{"hit"});
}
