// "Measure forces" through the real chain (thesis 3.4.1, 3.3.5): aramis-simamp's simulated contact force ->
// seqpacket CAN frames -> aramis-forced -> UDP -> the ControlUnit's force-acquisition thread -> its force
// exchange -> TeleopSession -> the master's force, with the program's amplification; the offset pedal resets the
// sensor offsets through the forwarder; force feedback switches off and on while running; a silent force link
// fades the feedback out.
#include <gtest/gtest.h>
#include <csignal>

#include <functional>
#include <thread>

#include "aramis/control/launcher.hpp"
#include "aramis/teleop/teleop_session.hpp"
#include "teleop_test_support.hpp"
#include "wait_for.hpp"

using namespace aramis;
using namespace aramis::teleop;
using kinematics::Transform;
using kinematics::Vector3;

namespace {

using test::kRate;
constexpr double kQuantum = 10.0 / 32768.0;  // one raw step at the default full scale (docs/protocols/force.md)
const Vector3 kContact(0.4, -0.3, 0.2);      // the simulated contact force, gauge frame G

using test::waitFor;

// The force chain of the default set-up, started once for the whole suite (robots left out: the session runs
// on the kinematic model, the forces are real).
class ForceChain : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setup_ = new aramis::model::SetUp(aramis::model::SetUp::loadNamed("default"));
    links_ = new control::LinkSettings(control::LinkSettings::load(*setup_));
    control::ControlUnitOptions o = links_->unitOptions();
    o.realtime = false;
    o.lock_memory = false;
    o.log = [](const std::string& line) { std::fprintf(stderr, "unit: %s\n", line.c_str()); };
    unit_ = new control::ControlUnit(*setup_, o);
    control::LaunchOptions so;
    so.robots = false;
    so.force_profile = "constant:0.4,-0.3,0.2";
    sims_ = new control::Launcher(*setup_, *links_, so);
    sims_->connectAll();
    sims_->attach(*unit_);
    unit_->start();
    sims_->waitReady();
    // Valid, and faded in: the session below runs faster than real time.
    ASSERT_TRUE(waitFor([] { return unit_->force(1).gain == 1.0; }));
  }
  static void TearDownTestSuite() {
    unit_->stop();
    delete sims_;
    delete unit_;
    delete links_;
    delete setup_;
  }

  // Runs the session at 1 kHz session time; every cycle takes the forces from the unit's exchange.
  struct Driver {
    TeleopSession& session;
    double t = 0.0;
    std::function<void(ConsoleInput&)> input = [](ConsoleInput&) {};
    void runUntil(double t1) {
      for (; t < t1 - 1e-12; t += 1.0 / kRate) {
        ConsoleInput in;
        in.t_s = t;
        in.masters[0] = {true, Transform::Identity(), false};
        for (std::size_t i = 0; i < in.gauge_force_n.size(); ++i)
          in.gauge_force_n[i] = unit_->feedbackForce(static_cast<int>(i) + 1);
        input(in);
        const TeleopOutput& out = session.step(in);
        if (out.flags.reset_force_offsets) unit_->resetForceOffsets();
      }
    }
  };

  // The session runs on its own clock, the force link on the real one: where the link stalled for a moment (a loaded
  // machine; the unit then fades its feedback gain out and in again over ForceLinkOptions::fade_s of real time), wait
  // until the link is steady again and take one more session cycle, so that the check sees the amplification alone.
  static void settle(Driver& d) {
    ASSERT_TRUE(
        waitFor([] { return unit_->force(1).valid && unit_->force(1).gain == 1.0; }, std::chrono::milliseconds(5000)))
        << "the force link did not come back";
    d.runUntil(d.t + 2.0 / kRate);
  }

  static void moveInAndConnect(TeleopSession& s, Driver& d) {
    s.start(d.t);
    d.runUntil(d.t + s.program().move_in_s + 0.01);
    ASSERT_EQ(s.phase(), SessionPhase::Ready);
    d.input = [](ConsoleInput& in) { in.pedals[kStartStop] = true; };
    d.runUntil(d.t + 0.002);
    d.input = [](ConsoleInput&) {};
    ASSERT_EQ(s.phase(), SessionPhase::Operating);
  }

  static aramis::model::SetUp* setup_;
  static control::LinkSettings* links_;
  static control::ControlUnit* unit_;
  static control::Launcher* sims_;
};

aramis::model::SetUp* ForceChain::setup_ = nullptr;
control::LinkSettings* ForceChain::links_ = nullptr;
control::ControlUnit* ForceChain::unit_ = nullptr;
control::Launcher* ForceChain::sims_ = nullptr;

TEST_F(ForceChain, ContactForcesComeBackWithTheChosenAmplification) {
  for (const double amplification : {1.0, 2.0, 3.0}) {
    Program program = Program::loadNamed("two-arms-camera-follow");
    program.force_feedback.amplification = amplification;
    TeleopSession s(*setup_, program, kRate);
    s.setForceFeedback(true);
    Driver d{s};
    moveInAndConnect(s, d);
    d.runUntil(d.t + program.force_feedback.fade_in_s + 0.1);
    settle(d);
    const control::ForceSample sample = unit_->force(1);
    ASSERT_TRUE(sample.valid);
    const std::optional<Vector3> measured = Vector3(sample.force_N[0], sample.force_N[1], sample.force_N[2]);
    EXPECT_NEAR((*measured - kContact).norm(), 0.0, 2 * kQuantum) << "the UDP chain carries the contact force";
    // The master force is the gauge force carried into frame P and amplified: its magnitude is the amplified one.
    EXPECT_NEAR(s.last().master_force_n[0].norm(), amplification * kContact.norm(), amplification * 4 * kQuantum)
        << "x" << amplification;
    s.setForceFeedback(false);  // switched off while running
    d.runUntil(d.t + 0.01);
    EXPECT_EQ(s.last().master_force_n[0], Vector3::Zero());
    s.setForceFeedback(true);  // and on again: fades back in
    d.runUntil(d.t + program.force_feedback.fade_in_s + 0.1);
    settle(d);
    EXPECT_NEAR(s.last().master_force_n[0].norm(), amplification * kContact.norm(), amplification * 4 * kQuantum);
  }
}

// Last in the suite: it zeroes the offsets of the shared chain.
TEST_F(ForceChain, ZOffsetPedalResetsTheSensorOffsetThroughTheForwarder) {
  Program program = Program::loadNamed("two-arms-camera-follow");
  ASSERT_FALSE(program.pedal("offset").empty());
  TeleopSession s(*setup_, program, kRate);
  s.setForceFeedback(true);
  Driver d{s};
  moveInAndConnect(s, d);
  d.runUntil(d.t + program.force_feedback.fade_in_s + 0.1);
  ASSERT_GT(s.last().master_force_n[0].norm(), 0.5 * kContact.norm());
  d.input = [](ConsoleInput& in) { in.pedals[kOffset] = true; };  // press...
  d.runUntil(d.t + 0.002);
  d.input = [](ConsoleInput&) {};  // ...release
  ASSERT_TRUE(waitFor([&] {
    const std::optional<Vector3> f = unit_->feedbackForce(1);
    return f && f->norm() < 2 * kQuantum;
  })) << "aramis-forced zeroed the offsets";
  d.runUntil(d.t + 0.01);
  EXPECT_LT(s.last().master_force_n[0].norm(), 3 * 4 * kQuantum) << "the contact force is now the zero";
}

}  // namespace
