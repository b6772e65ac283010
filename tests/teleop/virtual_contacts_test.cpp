// Virtual contacts (thesis fig. 3.5, docs/teleop.md "Virtual contacts"): the penetration of random points into
// random boxes lands on the surface and is the nearest such point (checked against points sampled on the faces),
// the force follows the sigmoid along the outward normal, rises monotonically into an object and vanishes beyond
// its reach; in a session the master feels the patient's surface under the driven tip, carried into frame P, and
// nothing once the contacts are switched off.
#include "aramis/teleop/virtual_contacts.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "aramis/kinematics/phantom.hpp"
#include "aramis/teleop/teleop_session.hpp"
#include "teleop_test_support.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::teleop;

namespace {

collision::Obb randomBox(aramis::test::Random& rnd) {
  collision::Obb b;
  b.center = kinematics::Vector3(rnd.uniform(-50, 50), rnd.uniform(-50, 50), rnd.uniform(-50, 50));
  b.axes = rnd.rotation().toRotationMatrix();
  b.half = kinematics::Vector3(rnd.uniform(2, 30), rnd.uniform(2, 30), rnd.uniform(2, 30));
  return b;
}

// The largest excess of a point over the box's slabs: 0 on the surface, < 0 inside.
double slabExcess(const collision::Obb& b, const kinematics::Vector3& p) {
  return ((b.axes.transpose() * (p - b.center)).cwiseAbs() - b.half).maxCoeff();
}

// The distance to the nearest of points sampled on the six faces (an upper bound of the true distance).
double sampledSurfaceDistance(const collision::Obb& b, const kinematics::Vector3& p, int n) {
  double best = 1e300;
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {-1.0, 1.0})
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          kinematics::Vector3 l;
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          l[axis] = side * b.half[axis];
          l[u] = b.half[u] * (2.0 * i / n - 1.0);
          l[v] = b.half[v] * (2.0 * j / n - 1.0);
          best = std::min(best, (b.center + b.axes * l - p).norm());
        }
  return best;
}

}  // namespace

TEST(VirtualContacts, PenetrationLandsOnTheNearestSurfacePoint) {
  aramis::test::Random rnd(305);
  for (int k = 0; k < 400; ++k) {
    const collision::Obb b = randomBox(rnd);
    const kinematics::Vector3 p =
        b.center + kinematics::Vector3(rnd.uniform(-60, 60), rnd.uniform(-60, 60), rnd.uniform(-60, 60));
    const Penetration pen = penetration(b, p);
    ASSERT_NEAR(pen.normal.norm(), 1.0, 1e-9);
    const kinematics::Vector3 on_surface = p + pen.depth_mm * pen.normal;  // out by the depth inside, in by it outside
    ASSERT_NEAR(slabExcess(b, on_surface), 0.0, 1e-9) << "case " << k;
    ASSERT_EQ(pen.depth_mm > 0.0, slabExcess(b, p) < 0.0) << "inside iff the depth is positive";
    const double sampled = sampledSurfaceDistance(b, p, 40);
    const double grid = (b.half.maxCoeff() * 2.0 / 40.0) * std::sqrt(2.0);
    ASSERT_LE(std::abs(pen.depth_mm), sampled + 1e-9) << "no sampled surface point is nearer";
    ASSERT_GE(std::abs(pen.depth_mm), sampled - grid) << "case " << k;
  }
}

TEST(VirtualContacts, ForceFollowsTheSigmoidAlongTheNormalAndEndsBeyondReach) {
  const model::PatientSurface floor{kinematics::Vector3(0, 100, 0), kinematics::Vector3(0, 1, 0)};
  const VirtualContactParams params{0.5, 3.0, 10.0};
  const VirtualContacts contacts({}, std::vector<model::PatientSurface>{floor}, params);
  double previous = 0.0;
  for (double y = 120.0; y >= 80.0; y -= 0.25) {
    const kinematics::Vector3 f = contacts.force(kinematics::Vector3(7, y, -3));
    const double depth = 100.0 - y;
    if (depth < -params.reach_mm) {
      ASSERT_EQ(f.norm(), 0.0) << "nothing beyond the reach, y " << y;
      continue;
    }
    ASSERT_NEAR(f.y(), params.max_force_n / (1.0 + std::exp(-params.hardness_per_mm * depth)), 1e-12);
    ASSERT_NEAR(f.x(), 0.0, 1e-12);
    ASSERT_NEAR(f.z(), 0.0, 1e-12);
    ASSERT_GE(f.y(), previous) << "rises monotonically into the tissue";
    previous = f.y();
  }
  EXPECT_NEAR(contacts.force(kinematics::Vector3(0, 100, 0)).y(), 1.5, 1e-12) << "half the force at the surface";
}

TEST(VirtualContacts, TheMasterFeelsThePatientSurfaceUnderTheDrivenTip) {
  const aramis::model::SetUp& setup = aramis::test::defaultSetup();
  ASSERT_TRUE(setup.patient_surface);
  Program program = Program::loadNamed("two-arms-manual");
  program.options.virtual_contacts = true;
  TeleopSession s(setup, program, aramis::test::kRate);
  double t = 0.0;
  double stylus_y = 0.0;
  bool startstop = false;
  const auto step = [&] {
    ConsoleInput in;
    in.t_s = t;
    in.masters[0] = {true, kinematics::translation(kinematics::Vector3(0, stylus_y, 0)), false};
    in.pedals[kStartStop] = startstop;
    t += 1.0 / aramis::test::kRate;
    return s.step(in);
  };
  s.start(t);
  while (s.phase() != SessionPhase::Ready) step();
  startstop = true;
  step();
  startstop = false;
  ASSERT_EQ(s.phase(), SessionPhase::Operating);
  const VirtualContacts reference({}, std::vector<model::PatientSurface>{*setup.patient_surface}, program.contacts);
  double deepest = -1e300;
  for (int i = 0; i < 3000; ++i) {
    stylus_y -= 0.05;  // 50 mm/s down: the tip goes down at half that
    const TeleopOutput& out = step();
    const kinematics::Vector3 tip = out.tracks[0].basis_T_tip.translation();
    const double depth = -(tip - setup.patient_surface->point_mm).dot(setup.patient_surface->normal);
    deepest = std::max(deepest, depth);
    const kinematics::Vector3 felt_in_basis = program.mapping.basis_R_phantom * out.master_force_n[0];
    const kinematics::Vector3 expected = reference.force(tip);
    ASSERT_LT((felt_in_basis - expected).norm(), 1e-9) << "at depth " << depth;
    if (depth > 0.0) {
      ASSERT_GT(felt_in_basis.dot(setup.patient_surface->normal), 1.4) << "pushed out of the tissue";
    }
  }
  ASSERT_GT(deepest, 2.0) << "the test must reach into the tissue";
  s.setVirtualContacts(false);
  EXPECT_EQ(step().master_force_n[0].norm(), 0.0) << "switched off while running";
}
