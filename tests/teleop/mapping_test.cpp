// Master-slave mapping, snap mode and force feedback (thesis 3.3.3, 3.4.2, 3.1.3),
// checked as invariants over random stylus poses against the thesis' matrix product
// written out independently here.
#include <gtest/gtest.h>

#include "aramis/teleop/force_feedback.hpp"
#include "aramis/teleop/master_slave_mapping.hpp"
#include "aramis/teleop/snap_mode.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::teleop;
using kinematics::Matrix3;
using kinematics::Transform;
using kinematics::Vector3;

namespace {

Transform randomStylus(aramis::test::Random& rnd) {
  return kinematics::makeTransform(rnd.rotation().toRotationMatrix(), rnd.unitVector() * rnd.uniform(0.0, 120.0));
}

// 0_V T = 0_P T * P_V T * Y_V T as 4x4 matrices, with the -90 degree stylus rotation about y.
Eigen::Matrix4d thesisProduct(const Matrix3& basis_R_p, const Vector3& basis_p_p, const Transform& stylus, double scale,
                              const Vector3& offset) {
  Eigen::Matrix4d p0 = Eigen::Matrix4d::Identity(), pv = Eigen::Matrix4d::Identity(), y = Eigen::Matrix4d::Identity(),
                  ry = Eigen::Matrix4d::Identity();
  p0.topLeftCorner<3, 3>() = basis_R_p;
  p0.topRightCorner<3, 1>() = basis_p_p;
  ry.topLeftCorner<3, 3>() << 0, 0, -1, 0, 1, 0, 1, 0, 0;  // Ry(-90 deg)
  pv.topLeftCorner<3, 3>() = stylus.linear();
  pv.topRightCorner<3, 1>() = scale * stylus.translation();
  y.topRightCorner<3, 1>() = offset;
  return p0 * pv * ry * y;
}

}  // namespace

TEST(MasterSlaveMapping, EqualsTheThesisProductAndPointsXvAlongTheStylus) {
  aramis::test::Random rnd(61);
  for (int i = 0; i < aramis::test::kPropertyCases; ++i) {
    MappingParams p;
    p.basis_R_phantom = rnd.rotation().toRotationMatrix();
    p.motion_scale = rnd.uniform(0.1, 2.0);
    p.instrument_offset_mm = rnd.unitVector() * rnd.uniform(0.0, 20.0);
    MasterSlaveMapping m(p);
    const Transform tip0 = kinematics::makeTransform(rnd.rotation().toRotationMatrix(), rnd.unitVector() * 1000.0);
    const Transform s0 = randomStylus(rnd), s1 = randomStylus(rnd);
    m.engage(s0, tip0);
    ASSERT_LT((m.map(s0).translation() - tip0.translation()).norm(), 1e-9) << "no jump at clutch-in";
    const Eigen::Matrix4d expected =
        thesisProduct(p.basis_R_phantom, m.placement(), s1, p.motion_scale, p.instrument_offset_mm);
    ASSERT_LT((m.map(s1).matrix() - expected).norm(), 1e-9);
    const Vector3 stylus_axis_in_basis = p.basis_R_phantom * s1.linear().col(2);
    ASSERT_LT((m.map(s1).linear().col(0) - stylus_axis_in_basis).norm(), 1e-12);
  }
}

TEST(MasterSlaveMapping, DisplacementsAreScaledStylusDisplacements) {
  aramis::test::Random rnd(62);
  MappingParams p;
  p.basis_R_phantom = thesisBasisRPhantom();
  p.motion_scale = 0.4;
  MasterSlaveMapping m(p);
  for (int i = 0; i < 1000; ++i) {
    const Transform a = randomStylus(rnd), b = randomStylus(rnd);
    const Vector3 d_tip = m.map(b).translation() - m.map(a).translation();
    const Vector3 d_stylus = p.basis_R_phantom * (b.translation() - a.translation());
    ASSERT_LT((d_tip - 0.4 * d_stylus).norm(), 1e-9);
  }
}

TEST(MasterSlaveMapping, CommandRespectsSpeedAndWorkspaceLimits) {
  aramis::test::Random rnd(63);
  MappingParams p;
  p.max_tip_speed_mm_s = 100.0;
  p.workspace_radius_mm = 50.0;
  MasterSlaveMapping m(p);
  m.engage(Transform::Identity(), kinematics::translation(p.workspace_centre_mm));
  Transform previous = kinematics::translation(p.workspace_centre_mm);
  for (int i = 0; i < 5000; ++i) {
    const double dt = rnd.uniform(0.0005, 0.01);
    const MappedTip c = m.command(randomStylus(rnd), previous, dt);
    ASSERT_LE((c.basis_T_tip.translation() - previous.translation()).norm(), 100.0 * dt + 1e-9);
    ASSERT_LE((c.basis_T_tip.translation() - p.workspace_centre_mm).norm(), 50.0 + 1e-9);
    previous = c.basis_T_tip;
  }
}

TEST(MasterSlaveMapping, OrientationErrorIsTheAngleAxisAngle) {
  aramis::test::Random rnd(64);
  MasterSlaveMapping m({});
  for (int i = 0; i < 1000; ++i) {
    const Transform s = randomStylus(rnd);
    const double angle = rnd.uniform(0.0, 3.0);
    Transform tip = m.map(s);
    tip.linear() = tip.linear() * Eigen::AngleAxisd(angle, rnd.unitVector()).toRotationMatrix();
    ASSERT_NEAR(m.orientationError(s, tip), angle, 1e-9);
  }
}

TEST(SnapMode, DeclutchSwitchReturnAlignEngage) {
  SnapMode snap({1, 3}, 1, {0.2});
  EXPECT_EQ(snap.state(), SnapState::Disconnected);
  snap.connect();
  EXPECT_TRUE(snap.drives()) << "connecting resets the PHANToM onto the instrument";
  snap.update(false, false, 0.5);
  EXPECT_TRUE(snap.drives());
  snap.update(true, false, 0.0);
  EXPECT_EQ(snap.state(), SnapState::Declutched);
  snap.update(true, false, 0.0);  // still held: no second press
  EXPECT_EQ(snap.state(), SnapState::Declutched);
  snap.update(false, false, 0.0);
  snap.update(true, false, 0.0);  // second press: next manipulator returns
  EXPECT_EQ(snap.state(), SnapState::Returning);
  EXPECT_EQ(snap.track(), 3);
  snap.update(false, false, 0.0);
  EXPECT_EQ(snap.state(), SnapState::Returning) << "waits for the initial posture";
  snap.update(false, true, 0.9);
  EXPECT_EQ(snap.state(), SnapState::Aligning);
  snap.update(false, true, 0.3);
  EXPECT_FALSE(snap.drives());
  snap.update(false, true, 0.15);
  EXPECT_TRUE(snap.drives());
  EXPECT_TRUE(snap.justEngaged());
  EXPECT_EQ(snap.track(), 3);
}

TEST(SnapMode, NeverEngagesAboveTheThreshold) {
  aramis::test::Random rnd(65);
  SnapMode snap({1, 2, 3, 4}, 2, {0.15});
  snap.connect();
  for (int i = 0; i < 20000; ++i) {
    const double error = rnd.uniform(0.0, 1.0);
    const bool was_engaged = snap.drives();
    snap.update(rnd.uniform(0, 1) < 0.1, rnd.uniform(0, 1) < 0.5, error);
    if (snap.drives() && !was_engaged) {
      ASSERT_LT(error, 0.15);
    }
  }
}

TEST(SnapMode, UnknownTrackRefused) { EXPECT_THROW(SnapMode({1, 3}, 2), std::invalid_argument); }

TEST(ForceFeedback, TransformsAmplifiesFadesAndClamps) {
  aramis::test::Random rnd(66);
  for (int i = 0; i < 2000; ++i) {
    const Matrix3 basis_r_p = rnd.rotation().toRotationMatrix();
    const Matrix3 basis_r_g = rnd.rotation().toRotationMatrix();
    ForceFeedbackParams p;
    p.amplification = rnd.uniform(1.0, 3.0);
    p.fade_in_s = 0.5;
    ForceFeedback ff(p, basis_r_p);
    const Vector3 f = rnd.unitVector() * rnd.uniform(0.0, 2.8);
    ASSERT_EQ(ff.step(f, basis_r_g, 0.001), Vector3::Zero()) << "off until enabled";
    ff.setEnabled(true);
    const Vector3 half = ff.step(f, basis_r_g, 0.25);
    const Vector3 expected = basis_r_p.transpose() * basis_r_g * f * p.amplification;
    ASSERT_LT((half - 0.5 * expected).norm(), 1e-9) << "halfway through the fade-in";
    const Vector3 full = ff.step(f, basis_r_g, 1.0);
    if (expected.norm() <= p.peak_force_n) {
      ASSERT_LT((full - expected).norm(), 1e-9);
    } else {
      ASSERT_NEAR(full.norm(), p.peak_force_n, 1e-9);
      ASSERT_GT(full.dot(expected), 0.0);
    }
    ff.setEnabled(false);
    ASSERT_EQ(ff.step(f, basis_r_g, 0.001), Vector3::Zero());
  }
}
