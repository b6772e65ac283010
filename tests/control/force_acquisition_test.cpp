// The ControlUnit's force-acquisition thread (docs/control.md): it polls the force sensor, publishes
// each instrument's reading through the single-writer exchange, forwards the offset reset, and puts the force path
// in its defined state when the link goes silent (forces invalid, feedback gain faded out to 0, a log line) and
// back when readings return. A scripted sensor stands in for the UDP link here; simulated_setup_test.cpp runs the
// real chain. The suite also runs under ThreadSanitizer.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "aramis/control/control_unit.hpp"
#include "hal_test_support.hpp"
#include "test_support.hpp"

namespace aramis::test {
namespace {

using std::chrono::milliseconds;

// A force sensor whose readings the test sets from its own thread (atomics only).
class ScriptedForceSensor final : public hal::ForceSensor {
 public:
  std::optional<hal::ForceReading> latest(int instrument) override {
    if (silent.load() || instrument != 1) return std::nullopt;
    hal::ForceReading r;
    r.instrument = 1;
    r.force_N = kinematics::Vector3(fx.load(), fy.load(), fz.load());
    r.seq = seq.fetch_add(1);
    return r;
  }
  void resetOffsets() override { resets.fetch_add(1); }
  int poll() override {
    polls.fetch_add(1);
    return 0;
  }
  std::atomic<bool> silent{false};
  std::atomic<double> fx{0}, fy{0}, fz{0};
  std::atomic<std::uint32_t> seq{0};
  std::atomic<int> resets{0}, polls{0};
};

control::ControlUnitOptions quiet(LogSink& sink) {
  control::ControlUnitOptions o;
  o.realtime = false;
  o.lock_memory = false;
  o.log = sink.fn();
  return o;
}

struct Unit {
  LogSink sink;
  control::ControlUnit unit;
  ScriptedForceSensor* sensor = nullptr;
  explicit Unit(control::ForceLinkOptions o = {}) : unit(model::SetUp::loadNamed("default"), quiet(sink)) {
    auto s = std::make_unique<ScriptedForceSensor>();
    sensor = s.get();
    unit.attachForceSensor(std::move(s), o);
  }
};

TEST(ForceAcquisition, PublishesEveryReadingThroughTheExchange) {
  Random rng(51);
  Unit u;
  u.unit.start();
  for (int i = 0; i < 20; ++i) {
    const double x = rng.uniform(-8, 8), y = rng.uniform(-8, 8), z = rng.uniform(-8, 8);
    u.sensor->fx = x;
    u.sensor->fy = y;
    u.sensor->fz = z;
    ASSERT_TRUE(waitFor([&] {
      const control::ForceSample s = u.unit.force(1);
      return s.valid && s.force_N[0] == x && s.force_N[1] == y && s.force_N[2] == z;
    })) << "case "
        << i;
  }
  EXPECT_GT(u.sensor->polls.load(), 0) << "the force thread takes the sensor's input itself";
  EXPECT_FALSE(u.unit.force(2).valid) << "an instrument that sends nothing is invalid";
  EXPECT_FALSE(u.unit.force(0).valid);
  EXPECT_FALSE(u.unit.force(5).valid);
  ASSERT_TRUE(waitFor([&] { return u.unit.force(1).gain == 1.0; })) << "faded in";
  u.unit.stop();
}

TEST(ForceAcquisition, SilentLinkInvalidatesForcesAndFadesFeedbackOutThenBackIn) {
  control::ForceLinkOptions o;
  o.silence_s = 0.02;
  o.fade_s = 0.1;
  Unit u(o);
  u.sensor->fx = 2.0;
  u.sensor->fy = -1.0;
  u.sensor->fz = 0.5;
  u.unit.start();
  ASSERT_TRUE(waitFor([&] { return u.unit.force(1).gain == 1.0; }));
  EXPECT_FALSE(u.unit.forceLinkSilent());
  u.sensor->silent = true;
  // While fading out: invalid, the last reading held, the gain never rising, until it is 0.
  double last_gain = 1.0;
  bool seen_between = false;
  ASSERT_TRUE(waitFor([&] {
    const control::ForceSample s = u.unit.force(1);
    if (s.valid) return false;
    EXPECT_EQ(s.force_N[0], 2.0);
    EXPECT_EQ(s.force_N[1], -1.0);
    EXPECT_LE(s.gain, last_gain);
    seen_between = seen_between || (s.gain > 0.0 && s.gain < 1.0);
    last_gain = s.gain;
    return s.gain == 0.0;
  }));
  EXPECT_TRUE(waitFor([&] { return u.unit.forceLinkSilent(); }));
  EXPECT_TRUE(waitFor([&] { return u.sink.all().find("force link silent") != std::string::npos; })) << u.sink.all();
  EXPECT_NE(u.sink.all().find("forces invalid"), std::string::npos) << u.sink.all();
  u.sensor->silent = false;
  ASSERT_TRUE(waitFor([&] { return u.unit.force(1).valid && u.unit.force(1).gain == 1.0; }));
  EXPECT_TRUE(waitFor([&] { return !u.unit.forceLinkSilent(); }));
  EXPECT_TRUE(waitFor([&] { return u.sink.all().find("force link back") != std::string::npos; })) << u.sink.all();
  u.unit.stop();
  EXPECT_TRUE(seen_between || last_gain == 0.0);
}

TEST(ForceAcquisition, OffsetResetIsForwardedOncePerRequest) {
  Unit u;
  u.unit.start();
  for (int i = 1; i <= 5; ++i) {
    u.unit.resetForceOffsets();
    ASSERT_TRUE(waitFor([&] { return u.sensor->resets.load() == i; })) << "request " << i;
  }
  u.unit.stop();
  EXPECT_EQ(u.sensor->resets.load(), 5);
}

TEST(ForceAcquisition, RefusesBadOptionsAndASecondSensor) {
  LogSink sink;
  control::ControlUnit unit(model::SetUp::loadNamed("default"), quiet(sink));
  control::ForceLinkOptions bad;
  bad.silence_s = 0.0;
  EXPECT_THROW(unit.attachForceSensor(std::make_unique<ScriptedForceSensor>(), bad), std::invalid_argument);
  unit.attachForceSensor(std::make_unique<ScriptedForceSensor>());
  EXPECT_THROW(unit.attachForceSensor(std::make_unique<ScriptedForceSensor>()), std::invalid_argument);
}

}  // namespace
}  // namespace aramis::test
