// Foot pedals (scripted from docs/formats/console-script.md, and the in-memory set of the GUI) and the
// simulated instrument's rate-limited servos.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <thread>

#include "aramis/hal/simulated_instrument.hpp"
#include "aramis/hal/simulated_pedals.hpp"
#include "device_test_support.hpp"
#include "test_support.hpp"

namespace aramis::test {
namespace {

TEST(ScriptedFootPedals, EachPedalHoldsItsRowUntilItsNextRow) {
  const auto dir = makeTempDir("pedals");
  std::ofstream(dir / "s.csv") << "t,device,x,y,z,qw,qx,qy,qz,button\n"
                                  "0.5,pedal-clutch,,,,,,,,1\n"
                                  "0.7,phantom-right,0,0,0,1,0,0,0,1\n"
                                  "1.0,pedal-clutch,,,,,,,,0\n"
                                  "1.2,pedal-camera,,,,,,,,1\n";
  hal::ScriptedFootPedals pedals(io::readMasterScript(dir / "s.csv"), {"snap"});
  const auto names = pedals.names();
  for (const char* n : {"startstop", "clutch", "offset", "estop", "camera", "snap"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  const auto expectAt = [&](double t, bool clutch, bool camera) {
    pedals.advanceTo(t);
    EXPECT_EQ(pedals.pressed("clutch"), clutch) << "t = " << t;
    EXPECT_EQ(pedals.pressed("camera"), camera) << "t = " << t;
    EXPECT_FALSE(pedals.pressed("estop"));
  };
  expectAt(0.0, false, false);
  expectAt(0.5, true, false);
  expectAt(0.99, true, false);
  expectAt(1.0, false, false);
  expectAt(5.0, false, true);
  EXPECT_THROW(pedals.pressed("accelerator"), std::out_of_range);
  std::filesystem::remove_all(dir);
}

TEST(MemoryFootPedals, PressedFromOneThreadSeenFromAnother) {
  hal::MemoryFootPedals pedals;
  EXPECT_EQ(pedals.names().size(), 4U);
  pedals.set("clutch", true);
  EXPECT_TRUE(pedals.pressed("clutch"));
  pedals.toggle("clutch");
  EXPECT_FALSE(pedals.pressed("clutch"));
  EXPECT_THROW(pedals.set("brake", true), std::out_of_range);
  std::atomic<bool> done{false};
  std::atomic<int> seen_pressed{0};
  std::thread reader([&] {
    while (!done.load())
      if (pedals.pressed("estop")) seen_pressed.fetch_add(1);
  });
  for (int i = 0; i < 2001; ++i) pedals.toggle("estop");
  done.store(true);
  reader.join();
  EXPECT_TRUE(pedals.pressed("estop")) << "an odd number of toggles";
}

TEST(SimulatedInstrument, ServosFollowCommandsWithinRangesAndSpeeds) {
  const auto desc = model::InstrumentDescription::loadNamed("endowrist");
  double now = 0.0;
  hal::SimulatedInstrument tool(desc, [&] { return now; });
  const kinematics::InstrumentGeometry& g = desc.geometry;
  Random rng(71);
  hal::InstrumentServos prev = tool.read();
  for (int i = 0; i < 2000; ++i) {
    if (i % 50 == 0) tool.write({rng.uniform(-6, 6), rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)});
    const hal::InstrumentServos target = tool.target();
    EXPECT_TRUE(g.roll.contains(target.shaft_roll_rad) && g.pitch.contains(target.wrist_rad) &&
                g.yaw.contains(target.finger1_rad) && g.yaw.contains(target.finger2_rad))
        << "targets clamped to the description's ranges";
    const double dt = rng.uniform(0.0005, 0.01);
    now += dt;
    const hal::InstrumentServos q = tool.read();
    EXPECT_LE(std::abs(q.shaft_roll_rad - prev.shaft_roll_rad), g.roll.max_speed_rad_s * dt + 1e-12);
    EXPECT_LE(std::abs(q.wrist_rad - prev.wrist_rad), g.pitch.max_speed_rad_s * dt + 1e-12);
    EXPECT_LE(std::abs(q.finger1_rad - prev.finger1_rad), g.yaw.max_speed_rad_s * dt + 1e-12);
    const double grip = tool.gripOpening();
    EXPECT_GE(grip, 0.0);
    EXPECT_LE(grip, 1.0);
    prev = q;
  }
  tool.write({0.5, 0.2, kinematics::deg2rad(45), kinematics::deg2rad(-45)});
  now += 10.0;
  const hal::InstrumentServos q = tool.read();
  EXPECT_DOUBLE_EQ(q.shaft_roll_rad, 0.5);
  EXPECT_DOUBLE_EQ(q.wrist_rad, 0.2);
  EXPECT_NEAR(tool.gripOpening(), 90.0 / 180.0, 1e-12) << "jaws 90 deg apart of a 180 deg yaw span";
}

TEST(SimulatedInstrument, EndoscopeHasNoWrist) {
  double now = 0.0;
  hal::SimulatedInstrument scope(model::InstrumentDescription::loadNamed("endoscope"), [&] { return now; });
  scope.write({0.3, 1.0, 1.0, -1.0});
  now += 10.0;
  const hal::InstrumentServos q = scope.read();
  EXPECT_DOUBLE_EQ(q.shaft_roll_rad, 0.3);
  EXPECT_EQ(q.wrist_rad, 0.0);
  EXPECT_EQ(q.finger1_rad, 0.0);
  EXPECT_EQ(scope.gripOpening(), 0.0);
}

}  // namespace
}  // namespace aramis::test
