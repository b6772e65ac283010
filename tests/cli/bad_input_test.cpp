// Bad input on the real aramis-cli (docs/cli.md "Exit codes", docs/formats/json.md): every class of bad
// input gives exit 2 (or the documented code) with a message naming what is wrong, and loses nothing.
// Each test fails if its class comes back.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "aramis/io/trajectory_csv.hpp"
#include "aramis/model/config_error.hpp"
#include "cli_runner.hpp"

using aramis::test::CliRun;

namespace {

CliRun cli(const std::string& args) { return aramis::test::runCli(args); }
std::string err() { return aramis::test::cliStderr(); }
bool mentions(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() / ("aramis_bad_" + std::to_string(::getpid()) + "_" +
                                                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name, std::ios::binary) << text;
    return path(name);
  }
  std::string read(const std::string& name) const {
    std::ifstream in(dir / name, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // Nothing but the files a test made itself: no output, no temporary.
  std::vector<std::string> leftovers(const std::vector<std::string>& inputs) const {
    std::vector<std::string> extra;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      if (std::find(inputs.begin(), inputs.end(), n) == inputs.end()) extra.push_back(n);
    }
    return extra;
  }
  // A two-track format-1 demonstration: `rows` rows per track from t0 every dt.
  std::string demo(const std::string& name, double t0, double dt, int rows) const {
    std::ostringstream o;
    o << "t,track,x,y,z,qw,qx,qy,qz,grip,fx,fy,fz\n" << std::setprecision(17);
    for (int k = 0; k < rows; ++k)
      for (int track = 1; track <= 2; ++track)
        o << t0 + k * dt << "," << track << "," << k * 0.1 << ",0,0,1,0,0,0,0,0,0,0\n";
    return write(name, o.str());
  }
  std::filesystem::path dir;
};

std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::ordered_json shippedModel(const std::string& kind, const std::string& name) {
  return nlohmann::ordered_json::parse(readText(aramis::model::resolveModel(kind, name)));
}

std::string nested(int levels) { return std::string(levels, '[') + "1" + std::string(levels, ']'); }
std::string nestedObject(int levels) {
  std::string s;
  for (int i = 0; i < levels; ++i) s += "{\"a\":";
  return s + "1" + std::string(levels, '}');
}

const char* kKeyframes = R"({"track": 1, "interpolation": "spline", "mode": "nonstop",
 "keyframes": [{"t": 0.0, "pose": [20, 1050, 0, 0.254, 0.475, -0.398, -0.743], "grip": 0},
               {"t": T1, "pose": [30, 1040, 20, 0.254, 0.475, -0.398, -0.743], "grip": 1}]})";

std::string keyframes(const std::string& t1) {
  std::string s = kKeyframes;
  s.replace(s.find("T1"), 2, t1);
  return s;
}

}  // namespace

// 1. Deeply nested JSON: every JSON reader refuses it by depth, without a crash (it was SIGSEGV at 100000).
TEST_F(BadInput, DeeplyNestedJsonIsRefusedByEveryReader) {
  const std::string deep = write("deep.json", nestedObject(100000));
  const std::string deep_array = write("deeparr.json", nested(100000));
  const std::string d = demo("d.csv", 0.0, 0.01, 10);
  const std::string script = write("script.csv", "t,device,x,y,z,qw,qx,qy,qz,button\n0,pedal-clutch,,,,,,,,0\n");
  const std::vector<std::string> commands = {
      "skill learn --task " + deep + " --demo " + d + " --db sqlite:" + path("s.db"),
      "keyframes --in " + deep + " --out " + path("o.csv"),
      "keyframes --in " + deep_array + " --out " + path("o.csv"),
      "reach --setup " + deep + " --samples 1",
      "ik --robot " + deep + " --in " + d + " --out " + path("o.csv"),
      "vobs --scene " + deep + " --track 1 --grid \"0 1050 0 0 0 1 1 0 0 60\" --out " + path("o.pgm"),
      "teleop --script " + script + " --setup default --program " + deep + " --out " + path("o.csv"),
  };
  for (const std::string& c : commands) {
    const CliRun r = cli(c);
    EXPECT_EQ(r.code, 2) << c << "\n" << err();
    EXPECT_TRUE(mentions(err(), "nested deeper than 64")) << c << "\n" << err();
  }
  // 64 levels are fine for the parser (the reader then names the unexpected structure instead).
  write("ok.json", nested(63));
  EXPECT_FALSE(mentions((cli("keyframes --in " + path("ok.json") + " --out " + path("o.csv")), err()), "deeper"));
  EXPECT_EQ(leftovers({"deep.json", "deeparr.json", "d.csv", "script.csv", "ok.json"}), std::vector<std::string>{});
}

// 14e. Duplicate keys are refused (the last one used to win), naming the key.
TEST_F(BadInput, DuplicateKeysAreRefused) {
  std::string kf = keyframes("1.5");
  kf.insert(1, "\"track\": 2, ");
  const std::string f = write("kf.json", kf);
  EXPECT_EQ(cli("keyframes --in " + f + " --out " + path("o.csv")).code, 2);
  EXPECT_TRUE(mentions(err(), "'track' appears twice")) << err();
  EXPECT_FALSE(std::filesystem::exists(path("o.csv")));
}

// 2. Safety checks that a degenerate cycle or plan used to skip.
TEST_F(BadInput, DegenerateCyclesAndPlansAreRefused) {
  const std::string kf = write("kf.json", keyframes("1.5"));
  for (const char* cycle : {"1e-300", "1e-9", "0", "-1", "nan"}) {
    EXPECT_EQ(cli("keyframes --in " + kf + " --cycle-ms " + cycle + " --out " + path("o.csv")).code, 2) << cycle;
    EXPECT_TRUE(mentions(err(), "--cycle-ms")) << err();
  }
  // A plan 1e-10 s long has no set-point between its ends to check.
  const std::string tiny = write("tiny.json", keyframes("1e-10"));
  EXPECT_EQ(cli("keyframes --in " + tiny + " --out " + path("o.csv")).code, 2);
  EXPECT_TRUE(mentions(err(), "keyframes[1].t")) << err();
  // A key-frame at t = 1e7 s asks for a billion set-points.
  const std::string far = write("far.json", keyframes("1e7"));
  EXPECT_EQ(cli("keyframes --in " + far + " --out " + path("o.csv")).code, 2);
  EXPECT_TRUE(mentions(err(), "3600")) << err();
  // controller.cycle_ms 0 in a robot file.
  nlohmann::ordered_json robot = shippedModel("robots", "melfa6sl");
  ASSERT_TRUE(robot.contains("controller"));
  robot["controller"]["cycle_ms"] = 0;
  const std::string rf = write("robot.json", robot.dump());
  const std::string poses = write("p.csv", "x,y,z,qw,qx,qy,qz\n0,0,1000,1,0,0,0\n");
  EXPECT_EQ(cli("ik --robot " + rf + " --in " + poses + " --out " + path("o.csv")).code, 2);
  EXPECT_TRUE(mentions(err(), "cycle_ms")) << err();
  EXPECT_EQ(leftovers({"kf.json", "tiny.json", "far.json", "robot.json", "p.csv"}), std::vector<std::string>{});
}

// 3. Outputs: a refused output never replaces an input, and an unwritable one is exit 2 naming the file.
TEST_F(BadInput, OutputNeverReplacesAnInputOrTheStore) {
  const std::string d = demo("d.csv", 0.0, 0.01, 5);
  const std::string before = read("d.csv");
  const std::string poses = write("p.csv", "x,y,z,qw,qx,qy,qz\n0,0,1000,1,0,0,0\n");
  EXPECT_EQ(cli("ik --robot melfa6sl --in " + poses + " --out " + poses).code, 2);
  EXPECT_TRUE(mentions(err(), "input of this run")) << err();
  const std::string store = "sqlite:" + path("s.db");
  ASSERT_EQ(cli("db import --db " + store + " " + d).code, 0) << err();
  EXPECT_EQ(cli("db export --db " + store + " --trajectory 1 --out " + path("s.db")).code, 2);
  EXPECT_TRUE(mentions(err(), "input of this run")) << err();
  EXPECT_EQ(cli("db list --db " + store + " trajectories").code, 0) << "the store survived";
  EXPECT_EQ(read("d.csv"), before);
  EXPECT_EQ(cli("db export --db " + store + " --trajectory 1 --out /nonexistent-dir/o.csv").code, 2);
  EXPECT_TRUE(mentions(err(), "/nonexistent-dir/o.csv")) << err();
  EXPECT_EQ(cli("db export --db " + store + " --trajectory 1 --out " + dir.string()).code, 2);
  EXPECT_TRUE(mentions(err(), "is a directory")) << err();
}

// 3. A symbolic link where the old fixed temporary (OUT.tmp) was is not followed.
TEST_F(BadInput, OutputDoesNotFollowALinkAtTheTemporaryName) {
  const std::string d = demo("d.csv", 0.0, 0.01, 5);
  const std::string victim = write("victim.txt", "keep me");
  std::filesystem::create_symlink(victim, path("o.csv.tmp"));
  const std::string store = "sqlite:" + path("s.db");
  ASSERT_EQ(cli("db import --db " + store + " " + d).code, 0) << err();
  ASSERT_EQ(cli("db export --db " + store + " --trajectory 1 --out " + path("o.csv")).code, 0) << err();
  EXPECT_EQ(read("victim.txt"), "keep me");
  EXPECT_EQ(aramis::io::readTrajectoryCsv(path("o.csv")).rowCount(), 10u);
}

// 4. Concurrent imports into a new store: both land (the schema is created once, under a lock).
TEST_F(BadInput, ConcurrentImportsIntoANewStoreBothLand) {
  const std::string d = demo("d.csv", 0.0, 0.01, 5);
  for (int trial = 0; trial < 6; ++trial) {
    const std::string store = "sqlite:" + path("s" + std::to_string(trial) + ".db");
    const std::string cmd = std::string(ARAMIS_CLI) + " db import --db " + store + " " + d + " >/dev/null 2>&1";
    std::vector<pid_t> kids;
    for (int k = 0; k < 3; ++k) {
      const pid_t pid = ::fork();
      if (pid == 0) ::_exit(WEXITSTATUS(std::system(cmd.c_str())));
      kids.push_back(pid);
    }
    for (const pid_t pid : kids) {
      int status = 0;
      ::waitpid(pid, &status, 0);
      EXPECT_EQ(WEXITSTATUS(status), 0) << "trial " << trial;
    }
    const CliRun list = cli("db list --db " + store + " trajectories");
    EXPECT_EQ(list.code, 0);
    EXPECT_TRUE(mentions(list.out, "\"id\":3")) << list.out;
  }
}

// 5. Writers keep every digit: unix-time stamps at 1 kHz survive export and re-import.
TEST_F(BadInput, ExportKeepsEveryDigitOfUnixTime) {
  const std::string d = demo("d.csv", 1766400000.0, 0.001, 50);
  const std::string store = "sqlite:" + path("s.db");
  ASSERT_EQ(cli("db import --db " + store + " " + d).code, 0) << err();
  ASSERT_EQ(cli("db export --db " + store + " --trajectory 1 --out " + path("o.csv")).code, 0) << err();
  const aramis::io::Recording back = aramis::io::readTrajectoryCsv(path("o.csv"));
  const aramis::io::Recording orig = aramis::io::readTrajectoryCsv(d);
  ASSERT_EQ(back.tracks.at(1).size(), 50u);
  for (std::size_t k = 0; k < 50; ++k) EXPECT_EQ(back.tracks.at(1)[k].t, orig.tracks.at(1)[k].t) << k;
  EXPECT_EQ(cli("db import --db " + store + " " + path("o.csv")).code, 0) << err();
}

// 8. One value must not ask for unbounded time or memory.
TEST_F(BadInput, ValuesThatWouldNeedUnboundedWorkAreRefused) {
  for (const auto& [key, value] : std::vector<std::pair<std::string, double>>{
           {"turn_step_mm", 1e-6}, {"resample_dt_s", 1e-12}, {"cluster_radius_mm", -1}}) {
    nlohmann::ordered_json task = shippedModel("tasks", "knot-tying");
    task["thresholds"][key] = value;
    const std::string f = write("task.json", task.dump());
    const CliRun r =
        cli("skill learn --task " + f + " --demo " + demo("d.csv", 0, 0.01, 10) + " --db sqlite:" + path("s.db"));
    EXPECT_EQ(r.code, 2) << key << "\n" << err();
    EXPECT_TRUE(mentions(err(), key) && mentions(err(), "allowed range")) << err();
  }
  // A demonstration row 1e6 s late.
  std::string late = read("d.csv");
  late += "1000000,1,0,0,0,1,0,0,0,0,0,0,0\n";
  const std::string f = write("late.csv", late);
  EXPECT_EQ(cli("skill learn --task knot-tying --demo " + f + " --db sqlite:" + path("s2.db")).code, 2);
  EXPECT_TRUE(mentions(err(), "spans")) << err();
  // A console script row at 1e6 s.
  const std::string script = write("script.csv",
                                   "t,device,x,y,z,qw,qx,qy,qz,button\n0,pedal-clutch,,,,,,,,0\n"
                                   "1000000,pedal-clutch,,,,,,,,1\n");
  EXPECT_EQ(cli("teleop --script " + script + " --setup default --out " + path("o.csv")).code, 2);
  EXPECT_TRUE(mentions(err(), "an hour")) << err();
  EXPECT_FALSE(std::filesystem::exists(path("o.csv")));
  for (const char* batch : {"-5", "1e12", "1.5"}) {
    EXPECT_EQ(cli(std::string("db record-bench --db sqlite:") + path("r.db") +
                  " --rate 10 --tracks 1 --seconds 1 --batch " + batch)
                  .code,
              2)
        << batch;
    EXPECT_TRUE(mentions(err(), "--batch")) << err();
  }
}

// 9. Inputs that used to exit 1 with a raw library message.
TEST_F(BadInput, NoExitOneOnBadInput) {
  std::filesystem::create_directories(path("model.json"));
  EXPECT_EQ(cli("reach --setup " + path("model.json") + " --samples 1").code, 2);
  EXPECT_TRUE(mentions(err(), "is a directory")) << err();
  nlohmann::ordered_json task = shippedModel("tasks", "knot-tying");
  task["tracks"][0]["learned"] = "yes";
  const std::string f = write("task.json", task.dump());
  EXPECT_EQ(
      cli("skill learn --task " + f + " --demo " + demo("d.csv", 0, 0.01, 10) + " --db sqlite:" + path("s.db")).code,
      2);
  EXPECT_TRUE(mentions(err(), "learned")) << err();
  EXPECT_TRUE(mentions(err(), "true or false")) << err();
  const std::string sf =
      write("scene.json", R"({"schema": "aramis.scene/1", "tracks": {"1": {"pose": [1e308, 0, 0, 1, 0, 0, 0]}}})");
  const CliRun r = cli("vobs --scene " + sf + " --track 1 --grid \"0 1050 0 0 0 1 1 0 0 60\" --out " + path("o.pgm"));
  EXPECT_EQ(r.code, 2) << err();
  const std::string garbled = write("garbled.db", std::string(8192, 'x'));
  EXPECT_EQ(cli("db list --db sqlite:" + garbled + " trajectories").code, 2) << err();
}

// 10. A name that is not UTF-8 is refused, and the store stays readable.
TEST_F(BadInput, NonUtf8NamesAreRefused) {
  const std::string d = demo("d.csv", 0.0, 0.01, 5);
  const std::string store = "sqlite:" + path("s.db");
  EXPECT_EQ(cli("db import --db " + store + " --name 'bad\xff' " + d).code, 2);
  EXPECT_TRUE(mentions(err(), "UTF-8")) << err();
  const std::string latin1 = demo("caf\xe9.csv", 0.0, 0.01, 5);
  EXPECT_EQ(cli("db import --db " + store + " '" + latin1 + "'").code, 2);
  EXPECT_EQ(cli("db list --db " + store + " trajectories").code, 0) << err();
}

// 11. import-jigsaws writes no invalid number and guesses no rotation.
TEST_F(BadInput, JigsawsRowsThatAreNotPosesAreRefused) {
  std::ifstream in(std::string(ARAMIS_TEST_DATA_DIR) + "/skill/jigsaws_fixture.csv");
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  std::stringstream rest;
  rest << in.rdbuf();
  std::vector<std::string> cells;
  std::stringstream cs(first);
  for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
  ASSERT_EQ(cells.size(), 76u);
  auto rowWith = [&](std::size_t from, std::size_t count, const std::string& value) {
    std::vector<std::string> v = cells;
    for (std::size_t i = from; i < from + count; ++i) v[i] = value;
    std::string line;
    for (std::size_t i = 0; i < v.size(); ++i) line += (i ? "," : "") + v[i];
    return header + "\n" + line + "\n" + rest.str();
  };
  for (const auto& [from, count, value, what] :
       std::vector<std::tuple<std::size_t, std::size_t, std::string, std::string>>{{57, 1, "1e308", "position"},
                                                                                   {60, 9, "0", "rotation"}}) {
    const std::string f = write("k.csv", rowWith(from, count, value));
    EXPECT_EQ(cli("skill import-jigsaws --in " + f + " --out " + path("o.csv")).code, 2) << what << "\n" << err();
    EXPECT_TRUE(mentions(err(), what)) << err();
    EXPECT_FALSE(std::filesystem::exists(path("o.csv")));
  }
}

// 12, 14. Arguments that make no sense.
TEST_F(BadInput, NonsenseArgumentsAreRefused) {
  for (const char* host : {"999.1.1.1", "''", "::1", "robot.example"}) {
    EXPECT_EQ(cli(std::string("robot --host ") + host + " --tcp 1 --udp 2 --motion sine --seconds 1").code, 2) << host;
    EXPECT_TRUE(mentions(err(), "--host")) << err();
  }
  for (const char* opt : {"--radius -1", "--radius 0", "--cone-deg 720"}) {
    EXPECT_EQ(cli(std::string("reach --samples 1 ") + opt).code, 2) << opt;
  }
  const std::string pairs = write("pairs.csv",
                                  "ax,ay,az,aqw,aqx,aqy,aqz,ahx,ahy,ahz,bx,by,bz,bqw,bqx,bqy,bqz,bhx,bhy,bhz\n"
                                  "1.7e308,0,0,1,0,0,0,1,1,1,-1.7e308,0,0,1,0,0,0,1,1,1\n");
  EXPECT_EQ(cli("obb --in " + pairs + " --out " + path("h.csv")).code, 2);
  EXPECT_FALSE(std::filesystem::exists(path("h.csv")));
  EXPECT_EQ(cli("db import --db sqlite::memory: " + demo("d.csv", 0, 0.01, 5)).code, 2);
  EXPECT_TRUE(mentions(err(), "keep nothing")) << err();
  EXPECT_EQ(cli("ik --robot melfa6sl --robot kr6 --in x --out y").code, 2);
  EXPECT_TRUE(mentions(err(), "given twice")) << err();
}

// 14b. Whole numbers and canonical keys: 1.5 is not track 1, nor are "01" and " 1".
TEST_F(BadInput, TracksAreWholeNumbersAndKeysCanonical) {
  nlohmann::ordered_json task = shippedModel("tasks", "knot-tying");
  task["tracks"][0]["track"] = 1.5;
  const std::string f = write("task.json", task.dump());
  EXPECT_EQ(
      cli("skill learn --task " + f + " --demo " + demo("d.csv", 0, 0.01, 10) + " --db sqlite:" + path("s.db")).code,
      2);
  EXPECT_TRUE(mentions(err(), "whole number")) << err();
  for (const char* key : {"01", " 1", "+1"}) {
    const std::string sf =
        write("scene.json", std::string(R"({"schema": "aramis.scene/1", "tracks": {")") + key + R"(": {}}})");
    EXPECT_EQ(cli("vobs --scene " + sf + " --track 1 --grid \"0 1050 0 0 0 1 1 0 0 60\" --out " + path("o.pgm")).code,
              2)
        << key;
    EXPECT_TRUE(mentions(err(), "track key")) << err();
  }
}

// 16. Messages that used to mislead.
TEST_F(BadInput, MessagesSayWhatIsWrong) {
  const std::string bom = write("bom.csv", "\xEF\xBB\xBFt,track,x,y,z,qw,qx,qy,qz,grip,fx,fy,fz\n");
  EXPECT_EQ(cli("db import --db sqlite:" + path("s.db") + " " + bom).code, 2);
  EXPECT_TRUE(mentions(err(), "byte-order mark")) << err();
  const std::string close = write("close.csv",
                                  "t,track,x,y,z,qw,qx,qy,qz,grip,fx,fy,fz\n0.01,1,0,0,0,1,0,0,0,0,0,0,0\n"
                                  "0.009999999999,1,0,0,0,1,0,0,0,0,0,0,0\n");
  EXPECT_EQ(cli("db import --db sqlite:" + path("s.db") + " " + close).code, 2);
  EXPECT_TRUE(mentions(err(), "0.009999999999")) << err();
  EXPECT_EQ(
      cli("db export --db sqlite:" + path("s.db") + " --trajectory 99999999999999999999 --out " + path("o.csv")).code,
      2);
  EXPECT_TRUE(mentions(err(), "99999999999999999999")) << err();
  const std::string script = write("script.csv", "t,device,x,y,z,qw,qx,qy,qz,button\n0,pedal-nosuch,,,,,,,,1\n");
  EXPECT_EQ(cli("teleop --script " + script + " --setup default --out " + path("o.csv")).code, 2);
  EXPECT_TRUE(mentions(err(), script)) << err();
}

// 17. A store on read-only media (file and folder without write permission) can be listed and exported; an
// import into it is refused (exit 2) instead of "attempt to write a readonly database" on every read.
TEST_F(BadInput, ReadOnlyStoreCanBeRead) {
  const std::string d = demo("d.csv", 0.0, 0.01, 5);
  const std::filesystem::path ro = dir / "ro";
  std::filesystem::create_directories(ro);
  const std::string store = "sqlite:" + (ro / "s.db").string();
  ASSERT_EQ(cli("db import --db " + store + " " + d).code, 0) << err();
  namespace fs = std::filesystem;
  fs::permissions(ro / "s.db", fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                          fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(dir, fs::perms::others_exec | fs::perms::others_read, fs::perm_options::add);
  fs::permissions(d, fs::perms::others_read, fs::perm_options::add);
  // root may write anything: run the reader as nobody, to whom the folder is read-only.
  const bool root = ::geteuid() == 0;
  auto runAs = [&](const std::string& args) {
    if (!root) return cli(args);
    const std::string cmd = "setpriv --reuid=65534 --regid=65534 --clear-groups " + std::string(ARAMIS_CLI) + " " +
                            args + " 2>" + aramis::test::cliErrFile();
    std::FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    const int status = pclose(p);
    return CliRun{WEXITSTATUS(status), out};
  };
  const CliRun list = runAs("db list --db " + store + " trajectories");
  EXPECT_EQ(list.code, 0) << err();
  EXPECT_TRUE(mentions(list.out, "\"rows\":10")) << list.out;
  const CliRun imp = runAs("db import --db " + store + " " + d);
  EXPECT_EQ(imp.code, 2) << err();
  EXPECT_TRUE(mentions(err(), "readonly") || mentions(err(), "read-only")) << err();
  fs::permissions(ro, fs::perms::owner_all, fs::perm_options::add);
}

// 9. A missing simulator binary is a controller that cannot be reached: exit 5 (docs/cli.md), never 1, and no
// output file is left.
TEST_F(BadInput, MissingSimulatorIsExit5) {
  const std::string script =
      write("s.csv", "t,device,x,y,z,qw,qx,qy,qz,button\n0,pedal-startstop,,,,,,,,1\n0.05,pedal-startstop,,,,,,,,0\n");
  const std::string env = "env ARAMIS_SIMROBOT=" + path("no-such-simrobot") + " ";
  const std::string cmd = env + ARAMIS_CLI + " teleop --script " + script + " --setup default --out " + path("o.csv");
  EXPECT_EQ(WEXITSTATUS(std::system((cmd + " 2>/dev/null").c_str())), 5);
  EXPECT_EQ(WEXITSTATUS(std::system((env + ARAMIS_CLI + " rt-bench --seconds 1 >/dev/null 2>&1").c_str())), 5);
  EXPECT_FALSE(std::filesystem::exists(path("o.csv")));
}
