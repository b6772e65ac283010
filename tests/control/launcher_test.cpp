// The real operating room on one machine (docs/control.md "Launching the set-up"): four aramis-simrobot
// processes started by hand as if they were MELFA controllers on the network, aramis-simamp and aramis-forced as
// if on the force computer, and a set-up file that points at their addresses with every simulator switch off.
// The Launcher connects exactly what the file names (it starts no process), drives the robots through a
// ControlUnit, and refuses a missing controller, CAN interface, forwarder or device node naming the device and
// its set-up key before anything moved.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "aramis/control/launcher.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/model/phantom_description.hpp"
#include "room_support.hpp"

namespace aramis::test {
namespace {

using control::DeviceKind;
using control::DeviceState;

control::LaunchOptions noConsole() {
  control::LaunchOptions o;
  o.masters = o.pedals = false;
  return o;
}

std::size_t indexOf(const control::Launcher& l, DeviceKind kind, int track = 0) {
  for (std::size_t i = 0; i < l.size(); ++i)
    if (l.device(i).kind == kind && l.device(i).track == track) return i;
  ADD_FAILURE() << "no device of kind " << control::toString(kind) << " track " << track;
  return 0;
}

TEST(Launcher, DrivesHandStartedControllersExactlyAsTheSetUpFileNamesThem) {
  HandStartedRoom room;
  const aramis::model::SetUp setup = room.setup();
  const control::LinkSettings links = control::LinkSettings::load(setup);
  LogSink sink;
  control::ControlUnit unit(setup, quietUnit(sink, links));
  control::Launcher launcher(setup, links, noConsole());
  ASSERT_EQ(launcher.size(), setup.tracks.size() + 1);
  for (const control::DeviceStatus& d : launcher.devices()) {
    EXPECT_FALSE(d.simulated) << d.name;
    EXPECT_EQ(d.state, DeviceState::Disconnected) << d.name;
  }
  launcher.connectAll();
  EXPECT_TRUE(launcher.helperPids().empty()) << "the launcher started no process: the file names no simulator";
  for (const control::DeviceStatus& d : launcher.devices()) EXPECT_EQ(d.state, DeviceState::Connected) << d.name;
  EXPECT_NE(launcher.device(0).where.find(std::to_string(room.controller(0).tcp())), std::string::npos)
      << launcher.device(0).where;
  launcher.servosOn();
  EXPECT_EQ(launcher.device(0).state, DeviceState::ServosOn);
  launcher.attach(unit);
  unit.useCollisionGate();
  unit.start();
  launcher.waitReady();
  for (const model::Track& t : setup.tracks) {
    EXPECT_EQ(launcher.device(indexOf(launcher, DeviceKind::Robot, t.id)).state, DeviceState::RealTime);
    kinematics::Joints q = t.home;
    q[5] += 2.0 * kDeg;
    unit.command(t.id, q);
  }
  for (const model::Track& t : setup.tracks) {
    kinematics::Joints q = t.home;
    q[5] += 2.0 * kDeg;
    EXPECT_TRUE(waitFor([&] { return std::abs(unit.robot(t.id).measured[5] - q[5]) < 0.01 * kDeg; }))
        << "track " << t.id << " follows on its hand-started controller";
  }
  const control::ForceSample f = unit.force(2);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.force_N[1], -1.0, 1e-3) << "the hand-started amplifier's profile arrives";
  EXPECT_FALSE(unit.emergencyStopped()) << unit.stopReason();
  unit.stop();
  launcher.detach();
  launcher.servosOff();
  EXPECT_EQ(launcher.device(0).state, DeviceState::Connected) << "the link stays after the unit ends";
}

TEST(Launcher, RefusesAMissingControllerNamingTrackAndKeyBeforeAnythingMoves) {
  const std::uint16_t dead = deadPort(SOCK_STREAM);
  HandStartedRoom room([dead](nlohmann::json& j) { j["links"]["robots"][1]["tcp_port"] = dead; });
  const aramis::model::SetUp setup = room.setup();
  control::LaunchOptions o = noConsole();
  o.forces = false;
  control::Launcher launcher(setup, control::LinkSettings::load(setup), o);
  try {
    launcher.connectAll();
    FAIL() << "a controller that is not there was connected";
  } catch (const control::LaunchError& e) {
    EXPECT_EQ(e.key(), "links.robots[track 2].controller");
    EXPECT_NE(std::string(e.what()).find("track 2 (left)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("set-up key links.robots[track 2].controller"), std::string::npos);
  }
  EXPECT_EQ(launcher.device(0).state, DeviceState::Connected) << "track 1 connected, servos off";
  EXPECT_EQ(launcher.device(1).state, DeviceState::Fault);
  EXPECT_FALSE(launcher.device(1).fault.empty());
  EXPECT_EQ(launcher.device(2).state, DeviceState::Disconnected) << "connecting stops at the first refusal";
  // The user's choice: the missing one by its simulator, the rest as the file says.
  launcher.simulate(1);
  EXPECT_TRUE(launcher.device(1).simulated);
  launcher.connectAll();
  EXPECT_TRUE(launcher.allConnected());
  EXPECT_EQ(launcher.helperPids().size(), 1U) << "one simulator, for track 2 only";
}

TEST(Launcher, RefusesAMissingCanInterfaceNamingTheKey) {
  HandStartedRoom room([](nlohmann::json& j) {
    j["links"]["force"]["forwarder"] = "local";
    j["links"]["force"]["can"] = "socketcan:aramisnone7";
  });
  const aramis::model::SetUp setup = room.setup();
  control::LaunchOptions o = noConsole();
  o.robots = false;
  control::Launcher launcher(setup, control::LinkSettings::load(setup), o);
  try {
    launcher.connectAll();
    FAIL() << "a CAN interface that does not exist was used";
  } catch (const control::LaunchError& e) {
    EXPECT_EQ(e.key(), "links.force.can");
    EXPECT_NE(std::string(e.what()).find("aramisnone7"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(launcher.helperPids().empty()) << "no forwarder was started on it";
}

TEST(Launcher, RefusesAForceComputerThatSendsNothing) {
  const aramis::model::SetUp plain = aramis::model::SetUp::loadNamed("default");
  control::LinkSettings links = control::LinkSettings::load(plain);
  links.simulators.amplifier = false;
  links.force.forwarder = "remote";
  links.force.udp_port = deadPort(SOCK_DGRAM);
  control::LaunchOptions o = noConsole();
  o.robots = false;
  o.force_wait = std::chrono::milliseconds(200);
  control::Launcher launcher(plain, links, o);
  try {
    launcher.connectAll();
    FAIL() << "silence was taken for a forwarder";
  } catch (const control::LaunchError& e) {
    EXPECT_EQ(e.key(), "links.force.udp_port");
    EXPECT_NE(std::string(e.what()).find(std::to_string(links.force.udp_port)), std::string::npos) << e.what();
  }
}

TEST(Launcher, RefusesAMissingPhantomDeviceNodeNamingTheKey) {
  const std::filesystem::path device =
      std::filesystem::temp_directory_path() / ("aramis_kernel_phantom_" + std::to_string(::getpid()) + ".json");
  std::ofstream(device) << R"({"schema": "aramis.phantom-device/1", "name": "phantom-right", "backend": "kernel",
    "kernel": {"device": "/dev/aramis-no-phantom", "counts_per_rad": [1, 1, 1, 1, 1, 1],
               "zero_counts": [0, 0, 0, 0, 0, 0], "dac_per_sigma": [1, 1, 1]}})";
  const aramis::model::SetUp plain = aramis::model::SetUp::loadNamed("default");
  control::LinkSettings links = control::LinkSettings::load(plain);
  links.phantoms = {{device, "links.phantoms[0]"}};
  control::LaunchOptions o;
  o.robots = o.forces = o.pedals = false;
  control::Launcher launcher(plain, links, o);
  try {
    launcher.connectAll();
    FAIL() << "a device node that does not exist was opened";
  } catch (const control::LaunchError& e) {
    EXPECT_EQ(e.key(), "links.phantoms[0].device");
    EXPECT_NE(std::string(e.what()).find("/dev/aramis-no-phantom"), std::string::npos) << e.what();
  }
  launcher.simulate(0);
  EXPECT_TRUE(launcher.connect(0)) << launcher.device(0).fault;
  EXPECT_TRUE(launcher.device(0).simulated);
  std::filesystem::remove(device);
}

TEST(Launcher, TheDefaultSetUpIsSimulatedThroughTheSamePath) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const control::LinkSettings links = control::LinkSettings::load(setup);
  LogSink sink;
  control::ControlUnit unit(setup, quietUnit(sink, links));
  control::Launcher launcher(setup, links);
  for (const control::DeviceStatus& d : launcher.devices())
    EXPECT_TRUE(d.simulated || d.kind == DeviceKind::Master) << d.name;
  launcher.launch(unit);
  EXPECT_EQ(unit.phantomCount(), links.phantoms.size()) << "the masters of links.phantoms run on the unit";
  ASSERT_NE(launcher.pedals(), nullptr);
  EXPECT_FALSE(launcher.pedals()->pressed("clutch"));
  EXPECT_TRUE(waitFor([&] { return unit.phantom(0).frame > 10; })) << "the PHANToM thread serves the master";
  EXPECT_NO_THROW(launcher.requireStartPosture({{1, setup.track(1).home}}));
  kinematics::Joints away = setup.track(2).home;
  away[1] += 3.0 * kDeg;
  try {
    launcher.requireStartPosture({{2, away}});
    FAIL() << "a robot 3 deg from the start was accepted";
  } catch (const control::LaunchError& e) {
    EXPECT_EQ(e.key(), "links.robots[track 2]");
    EXPECT_NE(std::string(e.what()).find("joint 2"), std::string::npos) << e.what();
  }
  EXPECT_GT(unit.robot(1).ticks, 0U);
}

// The pose of master `i` that the unit publishes, as an offset from the device's workspace centre.
kinematics::Vector3 publishedOffset(const control::ControlUnit& unit, std::size_t i) {
  const control::PhantomSample s = unit.phantom(i);
  const kinematics::Vector3 centre =
      hal::defaultWorkspaceCenter(model::loadPhantomGeometry(model::resolveModel("phantoms", "premium15")));
  return kinematics::Vector3(s.pose[12], s.pose[13], s.pose[14]) - centre;
}

// Waits until master `i` has served `frames` more servo frames than now.
bool waitFrames(const control::ControlUnit& unit, std::size_t i, std::uint64_t frames) {
  const std::uint64_t from = unit.phantom(i).frame;
  return waitFor([&] { return unit.phantom(i).frame >= from + frames; });
}

TEST(Launcher, HandMastersFollowTheirHandStylusAndAScriptedMasterItsScript) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("aramis_hand_masters_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "left.csv") << "t,device,x,y,z,qw,qx,qy,qz,button\n0,phantom-left,5,-7,3,1,0,0,0,1\n";
  std::ofstream(dir / "left.json") << R"({"schema": "aramis.phantom-device/1", "name": "phantom-left",
    "backend": "simulated", "simulated": {"script": "left.csv", "record_capacity": 100}})";
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  control::LinkSettings links = control::LinkSettings::load(setup);
  links.phantoms = {{model::resolveModel("devices", "phantom-right"), "links.phantoms[0]"},
                    {dir / "left.json", "links.phantoms[1]"}};
  control::LaunchOptions o;
  o.robots = o.forces = o.pedals = false;
  o.hand_masters = true;
  LogSink sink;
  control::ControlUnit unit(setup, quietUnit(sink, links));
  control::Launcher launcher(setup, links, o);
  EXPECT_EQ(launcher.handStylus(0), nullptr) << "not connected yet";
  launcher.connectAll();
  const std::shared_ptr<hal::HandStylus> right = launcher.handStylus(0);
  ASSERT_NE(right, nullptr) << "a simulated master without a script follows a HandStylus";
  EXPECT_EQ(launcher.handStylus(1), nullptr) << "a scripted master does not";
  EXPECT_EQ(launcher.handStylus(2), nullptr);
  EXPECT_NE(launcher.device(0).where.find("by hand"), std::string::npos) << launcher.device(0).where;
  launcher.attach(unit);
  unit.start();
  ASSERT_TRUE(waitFrames(unit, 0, 3));
  ASSERT_TRUE(waitFrames(unit, 1, 3)) << "both PHANToM threads serve";
  EXPECT_TRUE(publishedOffset(unit, 0).isZero(1e-9)) << "at rest in the centre";
  const kinematics::Vector3 scripted(5.0, -7.0, 3.0);
  EXPECT_TRUE(publishedOffset(unit, 1).isApprox(scripted, 1e-9)) << publishedOffset(unit, 1).transpose();

  right->moveBy({10.0, -20.0, 5.0});
  right->setButton(true);
  // Frame n+2 began after frame n was published, which is after the move: it carries the new pose.
  ASSERT_TRUE(waitFrames(unit, 0, 2));
  EXPECT_TRUE(publishedOffset(unit, 0).isApprox(kinematics::Vector3(10.0, -20.0, 5.0), 1e-9))
      << publishedOffset(unit, 0).transpose();
  EXPECT_TRUE(unit.phantom(0).button);
  right->moveBy({0.0, 0.0, -100.0});
  ASSERT_TRUE(waitFrames(unit, 0, 2));
  EXPECT_TRUE(publishedOffset(unit, 0).isApprox(kinematics::Vector3(10.0, -20.0, -40.0), 1e-9)) << "the box's floor";
  EXPECT_TRUE(publishedOffset(unit, 1).isApprox(scripted, 1e-9)) << "the scripted master is unaffected";
  EXPECT_TRUE(unit.phantom(1).button);

  unit.stop();
  launcher.detach();
  launcher.disconnectAll();
  launcher.connectAll();
  EXPECT_EQ(launcher.handStylus(0), right) << "the same stylus across a reconnect";
  std::filesystem::remove_all(dir);
}

TEST(Launcher, WithoutHandMastersNoMasterFollowsAHandStylus) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const control::LinkSettings links = control::LinkSettings::load(setup);
  control::LaunchOptions o;
  o.robots = o.forces = o.pedals = false;
  control::Launcher launcher(setup, links, o);
  launcher.connectAll();
  ASSERT_EQ(launcher.size(), 2U);
  EXPECT_EQ(launcher.handStylus(0), nullptr);
  EXPECT_EQ(launcher.handStylus(1), nullptr);
  EXPECT_EQ(launcher.device(0).where.find("by hand"), std::string::npos);
}

}  // namespace
}  // namespace aramis::test
