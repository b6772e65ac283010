// The simulated set-up (docs/control.md): the link settings of the set-up file are read and schema-checked, and
// the Launcher starts every simulator they name (one aramis-simrobot per track, aramis-simamp feeding CAN frames
// over a seqpacket socket, aramis-forced forwarding over UDP) so that forces arrive end to end in the ControlUnit's
// force exchange, the offset reset travels back through the forwarder, a dead forwarder puts the force path in its
// silent state, and no helper process survives.
#include <gtest/gtest.h>
#include <csignal>

#include <cerrno>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "aramis/control/launcher.hpp"
#include "aramis/model/config_error.hpp"
#include "hal_test_support.hpp"

namespace aramis::test {
namespace {

using std::chrono::milliseconds;

constexpr double kQuantum = 10.0 / 32768.0;  // one raw step at the default full scale (docs/protocols/force.md)

control::ControlUnitOptions quiet(LogSink& sink, const control::LinkSettings& links) {
  control::ControlUnitOptions o;
  o.realtime = false;
  o.lock_memory = false;
  o.log = sink.fn();
  return links.unitOptions(o);
}

bool processGone(pid_t pid) { return ::kill(pid, 0) == -1 && errno == ESRCH; }

std::string configError(const EditedSetUp& s) {
  try {
    control::LinkSettings::load(s.load());
  } catch (const model::ConfigError& e) {
    return e.what();
  }
  return {};
}

TEST(LinkSettings, DefaultSetUpNamesEveryLinkAndSimulator) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const control::LinkSettings l = control::LinkSettings::load(setup);
  ASSERT_EQ(l.robots.size(), setup.tracks.size());
  for (const model::Track& t : setup.tracks) {
    const control::RobotLinkSettings& r = l.robot(t.id);
    EXPECT_EQ(r.controller, "192.168.0.1" + std::to_string(t.id));
    EXPECT_EQ(r.tcp_port, 10001);
    EXPECT_EQ(r.udp_port, 10000);
  }
  EXPECT_EQ(l.robot_thread_period, milliseconds(3));
  EXPECT_EQ(l.phantom_period, milliseconds(1));
  EXPECT_TRUE(l.force.measure);
  EXPECT_EQ(l.force.can, "socketcan:can0");
  EXPECT_EQ(l.force.rate_hz, 1220.0);
  EXPECT_TRUE(l.simulators.robots);
  EXPECT_TRUE(l.simulators.amplifier);
  EXPECT_EQ(l.simulators.instruments, (std::vector<int>{1, 2, 3}));
  const control::ControlUnitOptions o = l.unitOptions();
  EXPECT_EQ(o.robot_period, milliseconds(3));
  EXPECT_EQ(o.phantom_period, milliseconds(1));
}

TEST(LinkSettings, OverridesPerTrackAndDefaultsWithoutALinksObject) {
  EditedSetUp edited([](nlohmann::json& j) {
    j["links"]["robots"] = nlohmann::json::array({{{"track", 3}, {"controller", "10.0.0.3"}, {"udp_port", 20003}}});
    j["links"]["phantom_rate_hz"] = 500;
    j["links"]["force"]["udp_port"] = 4711;
  });
  const control::LinkSettings l = control::LinkSettings::load(edited.load());
  EXPECT_EQ(l.robot(3).controller, "10.0.0.3");
  EXPECT_EQ(l.robot(3).udp_port, 20003);
  EXPECT_EQ(l.robot(3).tcp_port, 10001) << "from robot_defaults";
  EXPECT_EQ(l.robot(1).controller, "192.168.0.10") << "robot_defaults when a track is not listed";
  EXPECT_EQ(l.phantom_period, milliseconds(2));
  EXPECT_EQ(l.force.udp_port, 4711);
  EditedSetUp bare([](nlohmann::json& j) { j.erase("links"); });
  const control::LinkSettings d = control::LinkSettings::load(bare.load());
  EXPECT_EQ(d.robots.size(), 4U);
  EXPECT_EQ(d.robot_thread_period.count(), 0) << "derived from the controller cycle";
  EXPECT_TRUE(d.simulators.robots);
}

TEST(LinkSettings, RefusesUnknownKeysAndBadValuesNamingFileAndKey) {
  const std::vector<std::pair<std::function<void(nlohmann::json&)>, std::string>> cases = {
      {[](nlohmann::json& j) { j["links"]["force"]["udp_prot"] = 1; }, "unknown key 'udp_prot'"},
      {[](nlohmann::json& j) { j["links"]["frobnicate"] = true; }, "unknown key 'frobnicate'"},
      {[](nlohmann::json& j) { j["links"]["robot_defaults"]["tcp_port"] = 70000; }, "tcp_port"},
      {[](nlohmann::json& j) { j["links"]["robot_defaults"]["controller"] = "robot.local"; }, "not an IPv4"},
      {[](nlohmann::json& j) { j["links"]["robots"][0]["track"] = 7; }, "no track 7"},
      {[](nlohmann::json& j) { j["links"]["force"]["can"] = "can0"; }, "socketcan:IFACE"},
      {[](nlohmann::json& j) { j["links"]["force"]["silence_ms"] = 0; }, "silence_ms"},
      {[](nlohmann::json& j) { j["links"]["simulators"]["instruments"] = nlohmann::json::array({5}); }, "1..4"},
      {[](nlohmann::json& j) { j["links"]["simulators"]["robots"] = "yes"; }, "true or false"},
      {[](nlohmann::json& j) { j["links"]["robots"][0]["simulated"] = 1; }, "simulated"},
      {[](nlohmann::json& j) { j["links"]["robots"][0]["baud"] = 7; }, "baud"},
      {[](nlohmann::json& j) { j["links"]["robots"][0]["serial"] = ""; }, "serial"},
      {[](nlohmann::json& j) { j["links"]["force"]["forwarder"] = "elsewhere"; }, "forwarder"},
      {[](nlohmann::json& j) {
         j["links"]["pedals"] = {{"device", "/dev/input/event9"}, {"keys", {{"clutch", "KEY_NOPE"}}}};
       },
       "KEY_NOPE"},
      {[](nlohmann::json& j) {
         j["links"]["pedals"] = {{"keys", {{"clutch", 100000}}}};
       },
       "key code"},
      {[](nlohmann::json& j) {
         j["links"]["pedals"] = {{"simulated", false}};
       },
       "device"},
      {[](nlohmann::json& j) {
         j["links"]["phantoms"] = nlohmann::json::array({{{"device", "no-such-device"}}});
       },
       "no-such-device"},
      {[](nlohmann::json& j) {
         j["links"]["phantoms"] = nlohmann::json::array({{{"node", "/dev/x"}}});
       },
       "unknown key 'node'"},
  };
  for (const auto& [edit, expected] : cases) {
    EditedSetUp s(edit);
    const std::string error = configError(s);
    EXPECT_NE(error.find(expected), std::string::npos) << "expected '" << expected << "' in: " << error;
    EXPECT_NE(error.find(s.file()), std::string::npos) << "names the file: " << error;
  }
}

TEST(SimulatedSetUp, DefaultSetUpRunsCompleteAndDeliversForcesEndToEnd) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const control::LinkSettings links = control::LinkSettings::load(setup);
  LogSink sink;
  std::vector<pid_t> helpers;
  {
    control::ControlUnit unit(setup, quiet(sink, links));
    control::LaunchOptions o;
    o.force_profile = "constant:1.5,-2,0.25";
    control::Launcher sims(setup, links, o);
    sims.connectAll();
    sims.servosOn();
    sims.attach(unit);
    ASSERT_TRUE(sims.forces());
    helpers = sims.helperPids();
    ASSERT_EQ(helpers.size(), setup.tracks.size() + 2U)
        << "one aramis-simrobot per track, aramis-simamp, aramis-forced";
    unit.start();
    sims.waitReady();
    for (const model::Track& t : setup.tracks) EXPECT_TRUE(unit.robot(t.id).running) << "track " << t.id;
    for (int k : links.simulators.instruments) {
      const control::ForceSample f = unit.force(k);
      ASSERT_TRUE(f.valid) << "instrument " << k;
      EXPECT_NEAR(f.force_N[0], 1.5, 2 * kQuantum);
      EXPECT_NEAR(f.force_N[1], -2.0, 2 * kQuantum);
      EXPECT_NEAR(f.force_N[2], 0.25, 2 * kQuantum);
    }
    EXPECT_FALSE(unit.force(4).valid) << "the simulated amplifier sends for instruments 1..3 only";
    // The offset pedal: through UDP back to aramis-forced, which zeroes the amplifier offsets.
    unit.resetForceOffsets();
    EXPECT_TRUE(waitFor([&] {
      for (int k : links.simulators.instruments) {
        const control::ForceSample f = unit.force(k);
        if (!f.valid || std::abs(f.force_N[0]) > 2 * kQuantum || std::abs(f.force_N[1]) > 2 * kQuantum ||
            std::abs(f.force_N[2]) > 2 * kQuantum)
          return false;
      }
      return true;
    })) << "forces after the offset reset: "
        << unit.force(1).force_N[0] << " " << unit.force(1).force_N[1];
    EXPECT_FALSE(unit.emergencyStopped()) << unit.stopReason();
  }
  for (pid_t p : helpers) EXPECT_TRUE(processGone(p)) << "helper " << p << " reaped";
}

TEST(SimulatedSetUp, DeadForwarderPutsTheForcePathInItsSilentState) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const control::LinkSettings links = control::LinkSettings::load(setup);
  LogSink sink;
  control::ControlUnit unit(setup, quiet(sink, links));
  control::LaunchOptions o;
  o.robots = false;
  o.force_profile = "constant:1,1,1";
  control::Launcher sims(setup, links, o);
  sims.connectAll();
  sims.attach(unit);
  const std::vector<pid_t> helpers = sims.helperPids();
  ASSERT_EQ(helpers.size(), 2U);
  unit.start();
  sims.waitReady();
  ASSERT_FALSE(unit.forceLinkSilent());
  ::kill(helpers[1], SIGKILL);  // aramis-forced
  EXPECT_TRUE(waitFor([&] { return unit.forceLinkSilent(); }));
  EXPECT_TRUE(waitFor([&] { return unit.force(1).gain == 0.0 && !unit.force(1).valid; }));
  EXPECT_NE(sink.all().find("force link silent"), std::string::npos) << sink.all();
}

TEST(SimulatedSetUp, NoHelperSurvivesAFailedStart) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  control::LinkSettings links = control::LinkSettings::load(setup);
  links.force.receive_host = "127.0.0.1";
  control::LaunchOptions o;
  o.robots = false;
  o.force_profile = "nonsense:1";  // aramis-simamp refuses it: connecting throws, nothing is left running
  control::Launcher sims(setup, links, o);
  try {
    sims.connectAll();
    ADD_FAILURE() << "a refused force profile connected";
  } catch (const control::LaunchError& e) {
    EXPECT_EQ(e.key().rfind("links.force", 0), 0U) << e.what();
  }
  EXPECT_TRUE(sims.helperPids().empty());
  EXPECT_EQ(sims.device(sims.size() - 2).state, control::DeviceState::Fault);
}

}  // namespace
}  // namespace aramis::test
