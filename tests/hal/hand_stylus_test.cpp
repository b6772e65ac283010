// hal::HandStylus (docs/hal.md "HandStylus"): moves and turns in frame P, stays in its documented box, every point
// of which the shipped Premium 1.5 reaches; a SimulatedPhantom built on it follows it; a GUI-like writer and the
// 1 kHz servo reader on two threads see only whole samples (this suite also runs under ThreadSanitizer).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "aramis/hal/hand_stylus.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/model/phantom_description.hpp"

namespace aramis::test {
namespace {

kinematics::PhantomGeometry handPremium15() {
  return model::loadPhantomGeometry(model::resolveModel("phantoms", "premium15"));
}

TEST(HandStylus, MovesInFramePAndStopsAtEachFaceOfItsBox) {
  hal::HandStylus hand;
  EXPECT_TRUE(hand.sample().pose.isApprox(kinematics::Transform::Identity())) << "starts at the rest pose";
  hand.moveBy({3.0, -4.0, 5.0});
  EXPECT_TRUE(hand.sample().pose.translation().isApprox(kinematics::Vector3(3.0, -4.0, 5.0), 1e-12));
  hand.moveBy({100.0, 0.0, -200.0});
  EXPECT_EQ(hal::defaultHandStylusBox(), kinematics::Vector3(40.0, 60.0, 40.0));
  EXPECT_TRUE(hand.sample().pose.translation().isApprox(kinematics::Vector3(40.0, -4.0, -40.0), 1e-12))
      << "each axis stops at its face, the others keep their values";
  hand.moveBy({0.0, std::nan(""), 0.0});
  EXPECT_TRUE(hand.sample().pose.translation().isApprox(kinematics::Vector3(40.0, -4.0, -40.0), 1e-12))
      << "NaN ignored";
  hand.setButton(true);
  hand.rotateBy({0.1, 0.0, 0.0});
  hand.centre();
  EXPECT_TRUE(hand.sample().pose.isApprox(kinematics::Transform::Identity()));
  EXPECT_TRUE(hand.sample().button) << "centre() keeps the button";
  EXPECT_THROW(hal::HandStylus(kinematics::Vector3(10.0, 0.0, 10.0)), std::invalid_argument);
}

TEST(HandStylus, RotateByTurnsAboutAnAxisOfFramePAndKeepsThePosition) {
  hal::HandStylus hand;
  hand.moveBy({1.0, 2.0, 3.0});
  hand.rotateBy({0.0, 0.0, kinematics::kPi / 2.0});
  const kinematics::Transform p = hand.sample().pose;
  EXPECT_TRUE((p.linear() * kinematics::Vector3::UnitX()).isApprox(kinematics::Vector3::UnitY(), 1e-12));
  EXPECT_TRUE(p.translation().isApprox(kinematics::Vector3(1.0, 2.0, 3.0), 1e-12));
  hand.rotateBy({kinematics::kPi / 2.0, 0.0, 0.0});  // then about x_P: the stylus x (now y_P) turns into z_P
  EXPECT_TRUE(
      (hand.sample().pose.linear() * kinematics::Vector3::UnitX()).isApprox(kinematics::Vector3::UnitZ(), 1e-12));
  EXPECT_NEAR(hand.sample().pose.linear().determinant(), 1.0, 1e-12);
}

TEST(HandStylus, EveryPointOfTheDefaultBoxIsInsideThePremium15Workspace) {
  const kinematics::PhantomGeometry g = handPremium15();
  const kinematics::PhantomKinematics k(g);
  const kinematics::Vector3 centre = hal::defaultWorkspaceCenter(g);
  const kinematics::Vector3 box = hal::defaultHandStylusBox();
  int points = 0;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j)
      for (int l = -4; l <= 4; ++l) {
        const kinematics::Vector3 p = centre + box.cwiseProduct(kinematics::Vector3(i, j, l) / 4.0);
        ASSERT_TRUE(k.inverse(p).ok()) << "offset " << (p - centre).transpose() << " unreachable";
        EXPECT_GT(std::hypot(p.x(), p.y()), g.singularity_radius_mm + 100.0) << "far from the axis of servo 1";
        ++points;
      }
  EXPECT_EQ(points, 729);
}

TEST(HandStylus, ASimulatedPhantomOnItFollowsItsPoseAndButton) {
  hal::SimulatedPhantomConfig c;
  c.geometry = handPremium15();
  c.workspace_center_mm = hal::defaultWorkspaceCenter(c.geometry);
  c.record_capacity = 16;
  auto hand = std::make_shared<hal::HandStylus>();
  hal::SimulatedPhantom device(c, hal::handScript(hand));
  device.open();
  EXPECT_TRUE(device.servoFrame(kinematics::Vector3::Zero()).pose.translation().isApprox(c.workspace_center_mm, 1e-9));
  hand->moveBy({20.0, -30.0, 10.0});
  hand->rotateBy({0.0, 0.3, 0.0});
  hand->setButton(true);
  const hal::StylusState s = device.servoFrame(kinematics::Vector3::Zero());
  EXPECT_TRUE(s.pose.translation().isApprox(c.workspace_center_mm + kinematics::Vector3(20.0, -30.0, 10.0), 1e-9));
  EXPECT_TRUE(s.pose.linear().isApprox(Eigen::AngleAxisd(0.3, kinematics::Vector3::UnitY()).toRotationMatrix(), 1e-12));
  EXPECT_TRUE(s.button);
  hand->moveBy({500.0, 500.0, 500.0});
  const hal::StylusState corner = device.servoFrame(kinematics::Vector3::Zero());
  EXPECT_TRUE(corner.pose.translation().isApprox(c.workspace_center_mm + hal::defaultHandStylusBox(), 1e-9));
  EXPECT_EQ(device.outsideWorkspace(), 0U) << "a corner of the box is still inside the workspace";
  EXPECT_THROW(hal::handScript(nullptr), std::invalid_argument);
}

// A writer moving through samples whose fields all encode one counter k, and the servo reader at full speed: a
// torn read would mix two k.
TEST(HandStylus, AWriterAndTheServoReaderOnTwoThreadsSeeOnlyWholeSamples) {
  auto hand = std::make_shared<hal::HandStylus>(kinematics::Vector3(1e6, 1e6, 1e6));
  std::atomic<bool> done{false}, reading{false};
  constexpr int kWrites = 200000;
  std::thread writer([&] {
    while (!reading.load(std::memory_order_acquire)) std::this_thread::yield();
    for (int k = 1; k <= kWrites; ++k) {
      hal::StylusSample s;
      s.pose = kinematics::makeTransform(Eigen::AngleAxisd(k * 1e-5, kinematics::Vector3::UnitZ()).toRotationMatrix(),
                                         kinematics::Vector3(k, 2.0 * k, 3.0 * k));
      s.button = (k % 2) == 1;
      hand->set(s);
    }
    done.store(true, std::memory_order_release);
  });
  hal::StylusScript script = hal::handScript(hand);
  int torn = 0, reads = 0, between = 0;
  reading.store(true, std::memory_order_release);
  while (!done.load(std::memory_order_acquire) || reads < 1000) {
    const hal::StylusSample s = script(0.0);
    const double k = s.pose.translation().x();
    ++reads;
    if (k == 0.0) continue;  // the rest pose before the first write
    if (k < kWrites) ++between;
    const double angle = Eigen::AngleAxisd(s.pose.linear()).angle();
    if (s.pose.translation().y() != 2.0 * k || s.pose.translation().z() != 3.0 * k ||
        std::abs(angle - k * 1e-5) > 1e-9 || s.button != (static_cast<long>(k) % 2 == 1))
      ++torn;
  }
  writer.join();
  EXPECT_EQ(torn, 0) << "of " << reads << " reads";
  EXPECT_GT(between, 0) << "the reader ran while the writer wrote";
  EXPECT_EQ(hand->sample().pose.translation().x(), static_cast<double>(kWrites));
}

}  // namespace
}  // namespace aramis::test
