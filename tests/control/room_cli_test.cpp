// aramis-cli on the real operating room (docs/bringup.md): `keyframes --execute setup` and `teleop --robots
// setup` drive four hand-started controllers that the set-up file names, with every simulator switch off, and
// end where the same command ends on its own simulated robots (`sim`) within 0.01 deg, with every robot tick
// recorded; a missing controller or a robot that stands elsewhere exits 5 naming the track and the set-up key
// before anything moved.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "aramis/control/launcher.hpp"
#include "aramis/kinematics/arm_kinematics.hpp"
#include "cli_runner.hpp"
#include "room_support.hpp"

namespace aramis::test {
namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("aramis_room_" + std::to_string(::getpid()) + "_" + name);
}

// A short key-frame plan of the right instrument: from its home tip 4 mm along x and 3 mm down, in 1.5 s.
void writePlan(const std::filesystem::path& file) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const model::Track& t = setup.track(1);
  const kinematics::Transform tip = t.kinematics().tipPose(kinematics::ArmJoints{t.home, {}});
  const Eigen::Quaterniond q(tip.rotation());
  nlohmann::json frames = nlohmann::json::array();
  for (int k = 0; k < 2; ++k) {
    const kinematics::Vector3 p = tip.translation() + k * kinematics::Vector3(4.0, -3.0, 0.0);
    frames.push_back({{"t", 1.5 * k}, {"pose", {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()}}, {"grip", 0}});
  }
  std::ofstream(file)
      << nlohmann::json{{"track", 1}, {"interpolation", "spline"}, {"mode", "nonstop"}, {"keyframes", frames}}.dump();
}

std::map<int, kinematics::Joints> joints(const nlohmann::json& by_track) {
  std::map<int, kinematics::Joints> out;
  for (const auto& [track, values] : by_track.items()) {
    kinematics::Joints q;
    for (int j = 0; j < kinematics::kRobotDof; ++j) q[j] = values.at(static_cast<std::size_t>(j)).get<double>() * kDeg;
    out[std::stoi(track)] = q;
  }
  return out;
}

void expectSamePostures(const nlohmann::json& a, const nlohmann::json& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [track, values] : a.items())
    for (std::size_t j = 0; j < values.size(); ++j)
      EXPECT_NEAR(values[j].get<double>(), b.at(track)[j].get<double>(), 0.01)
          << "track " << track << " joint " << j + 1;
}

TEST(RoomCli, KeyframesExecuteOnTheControllersTheSetUpNames) {
  const auto plan = temp("kf.json");
  writePlan(plan);
  const CliRun sim =
      runCli("keyframes --in " + plan.string() + " --out " + temp("sim.csv").string() + " --execute sim");
  ASSERT_EQ(sim.code, 0) << cliStderr();
  const nlohmann::json s = nlohmann::json::parse(sim.out).at("executed");
  HandStartedRoom room({}, joints(s.at("start_deg")));
  const auto out = temp("room.csv");
  const CliRun r = runCli("keyframes --setup " + room.file() + " --in " + plan.string() + " --out " + out.string() +
                          " --execute setup");
  ASSERT_EQ(r.code, 0) << cliStderr();
  const nlohmann::json e = nlohmann::json::parse(r.out).at("executed");
  EXPECT_EQ(e.at("cycles"), s.at("cycles"));
  EXPECT_LT(e.at("final_error_deg").get<double>(), 0.01) << r.out;
  expectSamePostures(e.at("final_deg"), s.at("final_deg"));
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(RoomCli, KeyframesRefuseAMissingControllerOrARobotElsewhereWithExit5) {
  const auto plan = temp("kf2.json");
  writePlan(plan);
  const std::uint16_t dead = deadPort(SOCK_STREAM);
  {
    HandStartedRoom room([dead](nlohmann::json& j) { j["links"]["robots"][0]["tcp_port"] = dead; });
    const auto out = temp("dead.csv");
    const CliRun r = runCli("keyframes --setup " + room.file() + " --in " + plan.string() + " --out " + out.string() +
                            " --execute setup");
    EXPECT_EQ(r.code, 5) << r.out;
    EXPECT_NE(cliStderr().find("track 1 (right)"), std::string::npos) << cliStderr();
    EXPECT_NE(cliStderr().find("links.robots[track 1].controller"), std::string::npos) << cliStderr();
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  kinematics::Joints away = setup.track(1).home;
  away[0] += 5.0 * kDeg;
  HandStartedRoom room({}, {{1, away}});
  const CliRun r = runCli("keyframes --setup " + room.file() + " --in " + plan.string() + " --out " +
                          temp("away.csv").string() + " --execute setup");
  EXPECT_EQ(r.code, 5) << r.out;
  EXPECT_NE(cliStderr().find("joint 1 stands"), std::string::npos) << cliStderr();
  // Nothing moved: the controller still reports where it was started.
  control::LinkSettings links = control::LinkSettings::load(room.setup());
  LogSink sink;
  control::ControlUnit unit(room.setup(), quietUnit(sink, links));
  control::LaunchOptions o;
  o.forces = o.masters = o.pedals = false;
  control::Launcher check(room.setup(), links, o);
  check.launch(unit);
  EXPECT_NEAR(unit.robot(1).measured[0], away[0], 1e-4);
}

// 1.2 s of a small stylus circle, then the stylus rests until 3 s.
void writeScript(const std::filesystem::path& file) {
  std::ofstream out(file);
  out << "t,device,x,y,z,qw,qx,qy,qz,button\n";
  for (int i = 0; i <= 300; ++i) {
    const double t = i / 100.0, a = std::min(t, 1.2) * 2.0 * kinematics::kPi / 1.2;
    out << t << ",phantom-right," << 10.0 * std::sin(a) << "," << 10.0 * (1.0 - std::cos(a)) << ",0,1,0,0,0,0\n";
  }
}

TEST(RoomCli, TeleopDrivesTheControllersTheSetUpNamesAndRecordsEveryTick) {
  const auto script = temp("script.csv");
  writeScript(script);
  const CliRun sim = runCli("teleop --script " + script.string() + " --out " + temp("tsim.csv").string());
  ASSERT_EQ(sim.code, 0) << cliStderr();
  const nlohmann::json s = nlohmann::json::parse(sim.out);
  HandStartedRoom room({}, joints(s.at("start_deg")));
  const auto db = temp("room.sqlite");
  const auto run = temp("troom.csv");
  const CliRun r = runCli("teleop --robots setup --setup " + room.file() + " --script " + script.string() + " --out " +
                          run.string() + " --db sqlite:" + db.string());
  ASSERT_EQ(r.code, 0) << cliStderr();
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("final_phase"), s.at("final_phase"));
  expectSamePostures(j.at("final_deg"), s.at("final_deg"));
  const nlohmann::json rec = j.at("recording");
  EXPECT_EQ(rec.at("lost"), 0);
  EXPECT_EQ(rec.at("stored"), rec.at("generated"));
  EXPECT_EQ(rec.at("generated").get<long long>(), j.at("robot_ticks").get<long long>())
      << "one stored sample per robot tick of every track";
  std::filesystem::remove(db);
}

}  // namespace
}  // namespace aramis::test
