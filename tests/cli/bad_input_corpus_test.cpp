// Property test of the exit-code contract (docs/cli.md): every subcommand that reads a file runs over a generated
// corpus of mutations of a valid input (bytes flipped, lines cut, duplicated or dropped, numbers replaced by
// 1e308, -1, 0, NaN, huge or fractional values, quotes and brackets, non-UTF-8 bytes). Whatever the input, the
// exit code is one the contract lists (0, 2, 3, 4; never 1 or a signal), and a run that did not succeed leaves no
// output and no temporary behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "aramis/model/config_error.hpp"
#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

std::string fileText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One mutation of `text`, chosen and placed by `rng`.
std::string mutate(const std::string& text, std::mt19937& rng) {
  static const std::vector<std::string> tokens = {
      "1e308", "-1",  "0",      "NaN",      "1.5",       "99999999999999999999",
      "\"",    "{",   "]",      ",",        "",          "\xff\xfe",
      "null",  "-0",  "1e-300", "[[[[[[[[", "\"track\"", "\n",
      "#",     "true"};
  std::string s = text;
  if (s.empty()) return tokens[rng() % tokens.size()];
  const std::size_t at = rng() % s.size();
  switch (rng() % 6) {
    case 0: s[at] = static_cast<char>(rng() % 256); break;  // flip a byte
    case 1: s.resize(at); break;                            // truncate
    case 2: {                                               // a number -> a token
      const std::size_t b = s.find_first_of("0123456789", at);
      if (b == std::string::npos) break;
      const std::size_t e = s.find_first_not_of("0123456789.e-", b);
      s.replace(b, (e == std::string::npos ? s.size() : e) - b, tokens[rng() % tokens.size()]);
      break;
    }
    case 3: s.insert(at, tokens[rng() % tokens.size()]); break;  // insert a token
    case 4: {                                                    // duplicate a line
      const std::size_t b = s.rfind('\n', at), e = s.find('\n', at);
      const std::size_t from = b == std::string::npos ? 0 : b + 1;
      s.insert(from, s.substr(from, (e == std::string::npos ? s.size() : e + 1) - from));
      break;
    }
    default: {  // drop a line
      const std::size_t b = s.rfind('\n', at), e = s.find('\n', at);
      const std::size_t from = b == std::string::npos ? 0 : b + 1;
      s.erase(from, (e == std::string::npos ? s.size() : e + 1) - from);
      break;
    }
  }
  return s;
}

struct Subject {
  std::string name;     // the command under test, for messages
  std::string input;    // the file name its mutated input is written to
  std::string valid;    // the valid text that is mutated
  std::string command;  // aramis-cli arguments; IN, OUT and DIR are replaced by paths
};

class BadInputCorpus : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    dir =
        fs::temp_directory_path() / ("aramis_corpus_" + std::to_string(::getpid()) + "_" + std::to_string(GetParam()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

std::string demoText() {
  std::ostringstream o;
  o << "t,track,x,y,z,qw,qx,qy,qz,grip,fx,fy,fz\n";
  for (int k = 0; k < 30; ++k)
    for (int track = 1; track <= 2; ++track)
      o << 0.01 * k << "," << track << "," << 10 + 0.2 * k << ",1050," << track << ",1,0,0,0," << (k > 15)
        << ",0,0,0\n";
  return o.str();
}

// MEASURES.csv of 4 subjects under 3 conditions, two measures (docs/study.md).
std::string measuresText() {
  std::ostringstream o;
  o << "subject,condition,measure,value\n";
  for (int s = 1; s <= 4; ++s)
    for (const char* c : {"none", "x1", "x2"})
      for (const char* m : {"time_s", "peak_force_n_t1"})
        o << "s" << s << "," << c << "," << m << "," << 10 * s + c[1] % 7 << "\n";
  return o.str();
}

std::vector<Subject> subjects() {
  const std::string kf = R"({"track": 1, "interpolation": "spline", "mode": "nonstop",
 "keyframes": [{"t": 0.0, "pose": [20, 1050, 0, 0.254, 0.475, -0.398, -0.743], "grip": 0},
               {"t": 1.5, "pose": [30, 1040, 20, 0.254, 0.475, -0.398, -0.743], "grip": 1}]})";
  const std::string jigsaws = [] {
    std::ifstream in(std::string(ARAMIS_TEST_DATA_DIR) + "/skill/jigsaws_fixture.csv");
    std::string out, line;
    for (int i = 0; i < 40 && std::getline(in, line); ++i) out += line + "\n";
    return out;
  }();
  return {
      {"ik", "in.csv", "x,y,z,qw,qx,qy,qz\n0,300,900,1,0,0,0\n100,0,1000,0,1,0,0\n",
       "ik --robot melfa6sl --in IN --out OUT"},
      {"obb", "in.csv",
       "ax,ay,az,aqw,aqx,aqy,aqz,ahx,ahy,ahz,bx,by,bz,bqw,bqx,bqy,bqz,bhx,bhy,bhz\n"
       "0,0,0,1,0,0,0,1,1,1,1.5,0,0,1,0,0,0,1,1,1\n",
       "obb --in IN --out OUT"},
      {"keyframes", "in.json", kf, "keyframes --in IN --out OUT"},
      {"db import", "in.csv", demoText(), "db import --db sqlite:DIR/s.db IN"},
      {"skill learn (demo)", "in.csv", demoText(), "skill learn --task knot-tying --demo IN --db sqlite:DIR/s.db"},
      {"skill learn (task)", "in.json", fileText(aramis::model::resolveModel("tasks", "knot-tying")),
       "skill learn --task IN --demo DIR/demo.csv --db sqlite:DIR/s.db"},
      {"skill import-jigsaws", "in.csv", jigsaws, "skill import-jigsaws --in IN --out OUT"},
      {"teleop", "in.csv",
       "t,device,x,y,z,qw,qx,qy,qz,button\n0,pedal-startstop,,,,,,,,1\n0.05,pedal-startstop,,,,,,,,0\n",
       "teleop --script IN --setup default --robots model --out OUT"},
      {"vobs", "in.json", fileText(std::string(ARAMIS_TEST_DATA_DIR) + "/scenes/knot_default.json"),
       "vobs --scene IN --track 1 --grid \"0 1050 0 0 0 1 1 0 0 60\" --cells 10 --sub 2 --out OUT"},
      {"study stats", "in.csv", measuresText(), "study stats --in IN --out OUT"},
      {"study report", "in.csv", measuresText(), "study report --in IN --out OUT"},
      {"reach", "in.json", fileText(aramis::model::resolveModel("setups", "default")), "reach --setup IN --samples 5"},
  };
}

std::string substituted(std::string command, const fs::path& dir, const std::string& input) {
  auto replace = [&command](const std::string& what, const std::string& with) {
    for (std::size_t at = command.find(what); at != std::string::npos; at = command.find(what, at + with.size()))
      command.replace(at, what.size(), with);
  };
  replace("IN", (dir / input).string());
  replace("OUT", (dir / "out.file").string());
  replace("DIR", dir.string());
  return command;
}

}  // namespace

TEST_P(BadInputCorpus, EveryExitIsInTheContractAndNothingIsLeftBehind) {
  std::mt19937 rng(static_cast<unsigned>(1000 + GetParam()));
  const std::vector<Subject> all = subjects();
  int refused = 0;
  for (const Subject& s : all) {
    for (int round = 0; round < 12; ++round) {
      std::string text = mutate(s.valid, rng);
      if (rng() % 3 == 0) text = mutate(text, rng);
      { std::ofstream(dir / s.input, std::ios::binary) << text; }
      { std::ofstream(dir / "demo.csv") << demoText(); }
      const aramis::test::CliRun r = aramis::test::runCli(substituted(s.command, dir, s.input));
      const std::string err = aramis::test::cliStderr();
      EXPECT_TRUE(r.code == 0 || r.code == 2 || r.code == 3 || r.code == 4) << s.name << " exit " << r.code << "\n"
                                                                            << err << "\ninput:\n"
                                                                            << text.substr(0, 400);
      if (r.code == 2) {
        ++refused;
        EXPECT_FALSE(fs::exists(dir / "out.file")) << s.name << ": output left after a refusal";
        EXPECT_NE(err.find("aramis-cli: "), std::string::npos) << s.name << ": no message";
      }
      for (const auto& e : fs::directory_iterator(dir))
        EXPECT_NE(e.path().extension(), ".tmp") << s.name << ": temporary " << e.path() << " left behind";
      fs::remove_all(dir / "out.file");  // study report's output is a directory
      for (const char* f : {"s.db", "s.db-wal", "s.db-shm"}) fs::remove(dir / f);
    }
  }
  EXPECT_GT(refused, 20) << "the corpus should mostly be refused";
}

INSTANTIATE_TEST_SUITE_P(Seeds, BadInputCorpus, ::testing::Range(0, 3));
