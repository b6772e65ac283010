// The live console (docs/teleop.md "The live console"): a ConsoleLoop steps the session in its own thread with the
// masters of a running ControlUnit (two simulated PHANToMs whose styli the test moves while it runs), the pedals of
// an in-memory pedal set (what the GUI's pedal buttons press) and the forces of the simulated force chain
// (aramis-simamp -> aramis-forced -> UDP); the robots are real aramis-simrobot processes. The instrument follows
// the stylus, the masters are sent the fed-back force, the e-stop pedal stops everything.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>

#include "aramis/control/console_loop.hpp"
#include "aramis/control/control_unit.hpp"
#include "aramis/control/teleop_link.hpp"
#include "aramis/hal/simulated_pedals.hpp"
#include "aramis/hal/simulated_phantom.hpp"
#include "aramis/model/phantom_description.hpp"
#include "aramis/model/setup.hpp"
#include "hal_test_support.hpp"  // waitFor

namespace aramis::test {
namespace {

using namespace std::chrono_literals;

// A simulated master whose stylus sits `offset_z` mm along z_P from the workspace centre.
std::unique_ptr<hal::SimulatedPhantom> movableMaster(const std::string& name,
                                                     std::shared_ptr<std::atomic<double>> offset_z) {
  hal::SimulatedPhantomConfig c;
  c.name = name;
  c.geometry = model::loadPhantomGeometry(model::resolveModel("phantoms", "premium15"));
  c.workspace_center_mm = hal::defaultWorkspaceCenter(c.geometry);
  c.record_capacity = 200000;
  return std::make_unique<hal::SimulatedPhantom>(c, [offset_z](double) {
    hal::StylusSample s;
    s.pose = kinematics::translation(kinematics::Vector3(0.0, 0.0, offset_z->load(std::memory_order_relaxed)));
    return s;
  });
}

TEST(ConsoleLoop, LiveMastersDriveTheRobotsFeelTheForceAndTheEstopPedalStopsAll) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  teleop::Program program = teleop::Program::loadNamed("two-arms-manual");
  program.options.measure_forces = true;
  program.options.force_feedback = true;
  program.force_feedback.fade_in_s = 0.1;
  program.move_in_s = 0.5;
  teleop::TeleopSession session(setup, program, 1000.0);
  auto right_z = std::make_shared<std::atomic<double>>(0.0);
  auto left_z = std::make_shared<std::atomic<double>>(0.0);
  control::TeleopLinkOptions lo;
  lo.initial = session.startPostures();
  lo.forces = true;
  lo.force_profile = "constant:0,2,0";  // 2 N along y of every gauge frame
  auto right = movableMaster("phantom-right", right_z);
  const hal::SimulatedPhantom* right_device = right.get();
  lo.phantoms.push_back(std::move(right));
  lo.phantoms.push_back(movableMaster("phantom-left", left_z));
  control::TeleopLink link(setup, std::move(lo));
  std::vector<std::string> names = hal::standardPedals();
  names.emplace_back("snap");
  hal::MemoryFootPedals pedals(names);
  control::ConsoleLoopOptions options;
  options.realtime = false;
  control::ConsoleLoop loop(session, link, link.unit(), {&pedals}, options);
  loop.start();
  const auto phase = [&] { return loop.snapshot().out.phase; };
  ASSERT_TRUE(waitFor([&] { return phase() == teleop::SessionPhase::Ready; }, 10s)) << toString(phase());
  pedals.set("startstop", true);
  ASSERT_TRUE(waitFor([&] { return phase() == teleop::SessionPhase::Operating; }, 2s));
  pedals.set("startstop", false);
  std::this_thread::sleep_for(300ms);
  const kinematics::Vector3 before = loop.snapshot().out.tracks[0].basis_T_tip.translation();
  right_z->store(20.0);  // +z_P maps to -x_0, times the motion scale
  const kinematics::Vector3 expected =
      before + program.mapping.motion_scale * program.mapping.basis_R_phantom * kinematics::Vector3(0.0, 0.0, 20.0);
  EXPECT_TRUE(
      waitFor([&] { return (loop.snapshot().out.tracks[0].basis_T_tip.translation() - expected).norm() < 1.0; }, 5s))
      << "the measured tip of track 1 follows the stylus: at "
      << loop.snapshot().out.tracks[0].basis_T_tip.translation().transpose() << ", expected " << expected.transpose();
  const control::ConsoleSnapshot operating = loop.snapshot();
  EXPECT_TRUE(operating.out.tracks[0].driven);
  EXPECT_NEAR(operating.out.master_force_n[0].norm(), 2.0 * program.force_feedback.amplification, 0.2)
      << "the master is sent the instrument's force";
  pedals.set("estop", true);
  ASSERT_TRUE(waitFor([&] { return loop.ended(); }, 2s));
  EXPECT_TRUE(waitFor([&] { return link.unit().emergencyStopped(); }, 2s));
  loop.stop();
  link.stop();
  EXPECT_EQ(loop.snapshot().out.phase, teleop::SessionPhase::Stopped);
  // What the PHANToM thread displayed: the fed-back force reached the device.
  double largest = 0.0;
  for (const hal::ForceRecord& f : right_device->forces()) largest = std::max(largest, f.requested_n.norm());
  EXPECT_NEAR(largest, 2.0 * program.force_feedback.amplification, 0.2);
  const control::PeriodSummary latency = loop.latency();
  EXPECT_GT(latency.count, 100U) << "latency is measured over the driving cycles";
  std::printf("console loop: stylus sample to joint command p50 %.3f ms p99 %.3f ms (%llu cycles)\n", latency.p50_ms,
              latency.p99_ms, static_cast<unsigned long long>(latency.count));
}

TEST(ConsoleLoop, AProgramMasterTheUnitLacksIsNamed) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const teleop::Program program = teleop::Program::loadNamed("two-arms-manual");
  teleop::TeleopSession session(setup, program, 1000.0);
  control::TeleopLinkOptions lo;
  lo.initial = session.startPostures();
  lo.robots = false;
  lo.phantoms.push_back(movableMaster("phantom-right", std::make_shared<std::atomic<double>>(0.0)));
  control::TeleopLink link(setup, std::move(lo));
  try {
    control::ConsoleLoop loop(session, link, link.unit(), {});
    FAIL() << "accepted a program whose phantom-left is missing";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("phantom-left"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("links.phantoms"), std::string::npos) << e.what();
  }
  link.stop();
}

}  // namespace
}  // namespace aramis::test
