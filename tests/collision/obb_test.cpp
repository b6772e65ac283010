// The exact OBB test (thesis 3.2, docs/collision.md): hand-made cases with known answers, the thesis' corner-and-edge
// test as a counter-example, touching pairs built to a known distance, and at least 1,000,000 random pairs
// (with every degenerate family) against FCL's box-box collide.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include "aramis/collision/obb.hpp"
#include "obb_reference.hpp"

using namespace aramis;
using namespace aramis::collision;
using aramis::test::BoxPair;
using aramis::test::PairGenerator;
using aramis::test::PairKind;

namespace {

// About 1 s in the optimised build, 6 s with ASan+UBSan (-O1).
constexpr int kDefaultRandomPairs = 1000000;

// ARAMIS_OBB_PAIRS overrides the number of random pairs (never below 1000).
int randomPairs() {
  const char* s = std::getenv("ARAMIS_OBB_PAIRS");
  return s ? std::max(1000, std::atoi(s)) : kDefaultRandomPairs;
}

Obb axisBox(const Vector3& center, const Vector3& half) { return {center, Matrix3::Identity(), half}; }

Obb rotated(const Vector3& center, const Matrix3& axes, const Vector3& half) { return {center, axes, half}; }

std::string describe(const Obb& b) {
  std::ostringstream os;
  os.precision(17);
  os << "c=(" << b.center.transpose() << ") q=(" << kinematics::Quaternion(b.axes).coeffs().transpose() << ") h=("
     << b.half.transpose() << ")";
  return os.str();
}

}  // namespace

TEST(Obb, AxisAlignedFacesTouchAtExactlyTheirSum) {
  const Obb a = axisBox({0, 0, 0}, {1, 2, 3});
  EXPECT_TRUE(intersects(a, axisBox({2, 0, 0}, {1, 1, 1})));  // faces touch: closed boxes intersect
  EXPECT_TRUE(intersects(a, axisBox({2, 0, 0}, {1, 1, 1}), 0.0));
  EXPECT_FALSE(intersects(a, axisBox({2.001, 0, 0}, {1, 1, 1})));
  EXPECT_TRUE(intersects(a, axisBox({2.001, 0, 0}, {1, 1, 1}), 0.0011));  // closer than the tolerance
  EXPECT_FALSE(intersects(a, axisBox({0, 0, 6.5}, {1, 1, 3.4})));
  EXPECT_TRUE(intersects(a, axisBox({1.5, 2.5, 3.5}, {0.5, 0.5, 0.5})));          // corner on corner
  EXPECT_FALSE(intersects(a, axisBox({1.5, 2.5, 3.5}, {0.5, 0.5, 0.5}), -1e-3));  // not deeper than 1e-3
  EXPECT_TRUE(intersects(a, a));
  EXPECT_DOUBLE_EQ(separation(a, axisBox({5, 0, 0}, {1, 1, 1})), 3.0);
  EXPECT_NEAR(separation(a, axisBox({3, 4, 5}, {1, 1, 1})), std::sqrt(1.0 + 1.0 + 1.0), 1e-12);  // corners
  EXPECT_EQ(separation(a, a), 0.0);
}

TEST(Obb, EdgeAgainstEdgeNeedsTheCrossProductAxes) {
  // Two bars rotated 45 deg about different axes whose edges pass each other: the face axes all overlap,
  // only u_x x v_y separates them (a classic SAT case).
  const Matrix3 ra = Eigen::AngleAxisd(kinematics::kPi / 4, Vector3::UnitX()).toRotationMatrix();
  const Matrix3 rb = Eigen::AngleAxisd(kinematics::kPi / 4, Vector3::UnitY()).toRotationMatrix();
  const Obb a = rotated({0, 0, 0}, ra, {3, 1, 1});
  const double edge = std::sqrt(2.0);  // the edges of a and b stick out sqrt(2) along z
  for (const double gap : {-0.01, 0.01}) {
    const Obb b = rotated({0, 0, -2 * edge - gap}, rb, {1, 3, 1});
    // The edge of a along x at z = -sqrt2 and the edge of b along y at z = -sqrt2 - gap meet at the origin.
    EXPECT_EQ(intersects(a, b), gap < 0) << gap;
    EXPECT_EQ(intersects(b, a), gap < 0) << gap;
    for (int i = 0; i < 3; ++i) {
      const double c = std::abs((b.center - a.center).dot(a.axes.col(i)));
      double r = a.half[i];
      for (int j = 0; j < 3; ++j) r += b.half[j] * std::abs(a.axes.col(i).dot(b.axes.col(j)));
      EXPECT_LT(c, r) << "face axis " << i << " alone would separate";
    }
    if (gap > 0) {
      EXPECT_NEAR(separation(a, b), gap, 1e-12);
      EXPECT_NEAR(separatingGap(a, b), gap, 1e-12);
    }
  }
}

TEST(Obb, DegenerateBoxes) {
  const Obb plate = axisBox({0, 0, 0}, {5, 5, 0});
  const Obb needle_z = axisBox({1, 1, 0}, {0, 0, 2});
  const Obb point = axisBox({0.5, 0.5, 0}, {0, 0, 0});
  EXPECT_TRUE(intersects(plate, needle_z));
  EXPECT_TRUE(intersects(plate, point));
  EXPECT_TRUE(intersects(point, point));
  EXPECT_FALSE(intersects(point, axisBox({0.5, 0.5, 1e-3}, {0, 0, 0})));
  EXPECT_NEAR(separation(point, axisBox({0.5, 0.5, 1e-3}, {0, 0, 0})), 1e-3, 1e-15);
  // Two coplanar needles that do not meet: only the in-plane normal separates them, which the face axes of
  // a needle provide (its two zero extents span the plane perpendicular to it).
  const Matrix3 r = Eigen::AngleAxisd(0.3, Vector3::UnitZ()).toRotationMatrix();
  const Obb n1 = axisBox({0, 0, 0}, {1, 0, 0});
  const Obb n2 = rotated({0, 0.5, 0}, r, {1, 0, 0});
  const Obb n3 = rotated({0, 0.2, 0}, r, {1, 0, 0});
  EXPECT_FALSE(intersects(n1, n2));  // n2 reaches y = 0.5 - sin(0.3) = 0.204 > 0
  EXPECT_TRUE(intersects(n1, n3));   // n3 crosses y = 0 at x = -0.2 / tan(0.3)
  EXPECT_NEAR(separation(n1, n2), 0.5 - std::sin(0.3), 1e-12);
  // Collinear needles touching end to end, and overlapping.
  EXPECT_TRUE(intersects(n1, axisBox({2, 0, 0}, {1, 0, 0})));
  EXPECT_FALSE(intersects(n1, axisBox({2.01, 0, 0}, {1, 0, 0})));
  EXPECT_TRUE(intersects(n1, axisBox({1.5, 0, 0}, {1, 0, 0})));
  // Flat plates in one plane, side by side and overlapping; parallel plates 1e-3 apart.
  EXPECT_TRUE(intersects(plate, axisBox({10, 0, 0}, {5, 5, 0})));
  EXPECT_FALSE(intersects(plate, axisBox({10.01, 0, 0}, {5, 5, 0})));
  EXPECT_FALSE(intersects(plate, axisBox({1, 1, 1e-3}, {5, 5, 0})));
  EXPECT_NEAR(separation(plate, axisBox({1, 1, 1e-3}, {5, 5, 0})), 1e-3, 1e-15);
}

TEST(Obb, NeedleThroughPlateInBothOrdersWhereTheThesisTestMissesOne) {
  // A needle tilted 20 deg from the plate normal pierces the plate near its centre: no corner of either box
  // lies inside the other, the plate's edges are far from the needle, only the needle's edges cross the
  // plate's faces.
  const Matrix3 tilt = Eigen::AngleAxisd(kinematics::deg2rad(20.0), Vector3::UnitX()).toRotationMatrix();
  const Obb plate = rotated({0, 0, 0}, Matrix3::Identity(), {50, 50, 1});
  const Obb needle = rotated({2, 3, 0}, tilt, {0.2, 0.2, 30});
  EXPECT_TRUE(intersects(plate, needle));
  EXPECT_TRUE(intersects(needle, plate));
  EXPECT_TRUE(test::thesisCornerEdgeTest(plate, needle));   // the needle's edges cross the plate's faces
  EXPECT_FALSE(test::thesisCornerEdgeTest(needle, plate));  // the missed order (fig. 3.8 does not cover it)
  test::FclBoxPair fcl;
  EXPECT_TRUE(fcl.collide(needle, plate));
  EXPECT_TRUE(fcl.collide(plate, needle));
  // Moved beyond the plate edge along x it misses: all three agree.
  const Obb outside = rotated({60, 3, 0}, tilt, {0.2, 0.2, 30});
  EXPECT_FALSE(intersects(outside, plate));
  EXPECT_FALSE(test::thesisCornerEdgeTest(outside, plate));
  EXPECT_FALSE(fcl.collide(outside, plate));
}

TEST(Obb, ThesisTestMissesRandomNeedlesThroughPlatesThatTheSatFinds) {
  PairGenerator gen(11);
  int pierced = 0, thesis_missed = 0, thesis_missed_plate_first = 0;
  test::FclBoxPair fcl;
  for (int i = 0; i < 20000; ++i) {
    const BoxPair p = gen.next(PairKind::NeedleThroughPlate);  // a = needle, b = plate
    const bool sat = intersects(p.a, p.b, 0.0);
    ASSERT_EQ(sat, intersects(p.b, p.a, 0.0)) << i;
    if (!sat) continue;
    ++pierced;
    if (!test::thesisCornerEdgeTest(p.a, p.b)) ++thesis_missed;
    if (!test::thesisCornerEdgeTest(p.b, p.a)) ++thesis_missed_plate_first;
    EXPECT_TRUE(fcl.collide(p.a, p.b)) << i;
  }
  std::printf(
      "  %d of 20000 needles pierce their plate; the thesis test misses %d of them needle first, %d plate first\n",
      pierced, thesis_missed, thesis_missed_plate_first);
  EXPECT_GT(pierced, 10000);
  EXPECT_GT(thesis_missed, pierced / 2) << "the needle-first order should defeat the thesis test";
  EXPECT_EQ(thesis_missed_plate_first, 0) << "plate first, the needle's edges cross the plate's faces";
}

TEST(Obb, TouchingPairsFollowTheToleranceRule) {
  // The rule (obb.hpp): a pair at Euclidean distance <= tolerance intersects; a pair separated along one of
  // the 15 axes by more than the tolerance does not. Touching pairs are checked against it, not against FCL.
  PairGenerator gen(12);
  const double tol = kTouchToleranceMm;
  int checked_disjoint = 0;
  for (int i = 0; i < 40000; ++i) {
    const double s = std::pow(10.0, gen.random().uniform(-1.0, 3.0));
    const double gap = std::array<double, 5>{0.0, 0.5 * tol, -0.5 * tol, 2.0 * tol, 1e-3 * s}[i % 5];
    const test::TouchingPair t = gen.touching(s, gap);
    const auto pair = [&] { return describe(t.a) + " / " + describe(t.b) + " gap " + std::to_string(gap); };
    if (gap <= 0.5 * tol) {
      ASSERT_TRUE(intersects(t.a, t.b)) << i << " " << pair();
      ASSERT_TRUE(intersects(t.b, t.a)) << i << " " << pair();
      if (gap <= 0.0) {
        ASSERT_TRUE(intersects(t.a, t.b, 0.0)) << "exact contact at tolerance 0, case " << i << " " << pair();
      }
    } else if (t.separating_axis) {
      ASSERT_FALSE(intersects(t.a, t.b)) << i << " " << pair();
      ASSERT_FALSE(intersects(t.b, t.a)) << i << " " << pair();
      ++checked_disjoint;
    }
    if (gap >= 0.0) {
      // The exact distance is the gap (rounding: 1e-12 of the scale).
      ASSERT_NEAR(separation(t.a, t.b), gap, 1e-12 * s + 1e-15) << i << " " << pair();
      ASSERT_LE(separatingGap(t.a, t.b), gap + 1e-12 * s) << "the SAT gap is a lower bound, case " << i << pair();
    }
  }
  EXPECT_GT(checked_disjoint, 5000);
}

TEST(Obb, SeparationIsTheExactDistanceAndTheGapALowerBound) {
  PairGenerator gen(13);
  test::FclBoxPair fcl;
  int compared = 0;
  for (int i = 0; i < 20000; ++i) {
    const BoxPair p = gen.next(static_cast<PairKind>(i % static_cast<int>(PairKind::Count)));
    const double d = separation(p.a, p.b);
    EXPECT_NEAR(d, separation(p.b, p.a), 1e-9 * (1.0 + d)) << i;
    EXPECT_EQ(d == 0.0, intersects(p.a, p.b, 0.0)) << i;
    EXPECT_LE(separatingGap(p.a, p.b), d + 1e-9 * (1.0 + d)) << i;
    // Every corner of either box is at least d from the other box (a point-box distance by clamping).
    for (const Vector3& c : p.a.corners()) {
      const Vector3 local = p.b.axes.transpose() * (c - p.b.center);
      EXPECT_GE((local.cwiseAbs() - p.b.half).cwiseMax(0.0).norm(), d - 1e-9 * (1.0 + d)) << i;
    }
    // FCL's GJK distance as an independent reference, on well-separated, non-degenerate pairs.
    if (p.kind == PairKind::General && d > 1e-3 * p.a.half.maxCoeff()) {
      EXPECT_NEAR(fcl.distance(p.a, p.b), d, 1e-4 * d + 1e-6) << i << " " << describe(p.a) << " / " << describe(p.b);
      ++compared;
    }
  }
  EXPECT_GT(compared, 300);
}

TEST(Obb, AabbEnclosesTheBoxAndMeasuresDistance) {
  PairGenerator gen(14);
  for (int i = 0; i < 2000; ++i) {
    const BoxPair p = gen.next(PairKind::General);
    const Aabb a = Aabb::of(p.a), b = Aabb::of(p.b);
    for (const Vector3& c : p.a.corners()) {
      EXPECT_TRUE((c.array() >= a.min.array() - 1e-9).all() && (c.array() <= a.max.array() + 1e-9).all());
    }
    // Tight: some corner touches each face.
    double lo = 1e300;
    for (const Vector3& c : p.a.corners()) lo = std::min(lo, c.x());
    EXPECT_NEAR(lo, a.min.x(), 1e-9 * (1.0 + std::abs(lo)));
    if (intersects(p.a, p.b, 0.0)) {
      EXPECT_TRUE(a.overlaps(b));
    }
    EXPECT_LE(a.distance(b), separation(p.a, p.b) + 1e-9);
    Aabb u;
    EXPECT_TRUE(u.empty());
    EXPECT_FALSE(u.overlaps(a));
    u.extend(p.a);
    u.extend(p.b);
    EXPECT_TRUE(u.overlaps(a) && u.overlaps(b));
  }
}

// Issue 3 acceptance: >= 1,000,000 random pairs of every family agree with FCL outside the touching band.
// A disagreement is inside the band when the pair changes answer between tolerance -band and +band
// (ours), or when FCL reports contact for a pair our exact distance puts within the band.
TEST(Obb, MillionRandomPairsAgreeWithFcl) {
  const int n = randomPairs();
  PairGenerator gen(15);
  test::FclBoxPair fcl;
  const double band = kTouchToleranceMm;
  std::map<std::string, std::array<int, 3>> per_kind;  // pairs, hits, disagreements inside the band
  int mismatches = 0, in_band = 0, hits = 0;
  for (int i = 0; i < n; ++i) {
    const auto kind = static_cast<PairKind>(i % static_cast<int>(PairKind::Count));
    const BoxPair p = gen.next(kind);
    const bool ours = intersects(p.a, p.b, 0.0);
    auto& counts = per_kind[test::toString(kind)];
    ++counts[0];
    counts[1] += ours;
    hits += ours;
    if (ours != intersects(p.b, p.a, 0.0)) {
      ADD_FAILURE() << "asymmetric answer, case " << i << ": " << describe(p.a) << " / " << describe(p.b);
      continue;
    }
    if (kind == PairKind::Touching) {
      // The documented rule, not FCL, decides touching pairs: distance <= tolerance intersects (default
      // tolerance), a gap of twice the tolerance along a SAT axis does not. The exact test (tolerance 0) is
      // then compared with FCL like every other pair: all of them lie inside the band.
      const bool rule = intersects(p.a, p.b);
      if (p.gap <= 0.5 * band) {
        EXPECT_TRUE(rule) << "touching case " << i << ": " << describe(p.a) << " / " << describe(p.b);
      } else if (p.separating_axis) {
        EXPECT_FALSE(rule) << "case " << i << " 2x tolerance apart: " << describe(p.a) << " / " << describe(p.b);
      }
    }
    if (ours == fcl.collide(p.a, p.b)) continue;
    const bool band_pair = ours ? !intersects(p.a, p.b, -band) : separation(p.a, p.b) <= band;
    if (band_pair) {
      ++in_band;
      ++counts[2];
      continue;
    }
    if (++mismatches <= 10)
      ADD_FAILURE() << "case " << i << " (" << test::toString(kind) << "): ours " << ours << ", FCL " << !ours
                    << ", exact distance " << separation(p.a, p.b) << "\n  a " << describe(p.a) << "\n  b "
                    << describe(p.b);
  }
  for (const auto& [kind, c] : per_kind)
    std::printf("  %-22s %7d pairs %7d hits %5d FCL disagreements inside the %.0e mm band\n", kind.c_str(), c[0], c[1],
                c[2], band);
  std::printf("  %d pairs, %d hits, %d inside the band, %d mismatches\n", n, hits, in_band, mismatches);
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(hits, n / 5);
  EXPECT_LT(hits, n - n / 5);
}
