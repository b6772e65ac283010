// Event detection, smoothing and the geometric fits against independent references:
// analytic paths with known stops and extrema, random planes, similarities and affine maps.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "aramis/skill/decomposition.hpp"
#include "aramis/skill/events.hpp"
#include "aramis/skill/features.hpp"
#include "aramis/skill/sync_network.hpp"
#include "test_support.hpp"

namespace aramis::skill {
namespace {

using Vec = Eigen::Vector3d;

// A track sampled at `rate` from a position function, with 8-12 Hz tremor of `tremor` mm.
std::vector<io::TrajectorySample> sampled(double rate, double duration, const std::function<Vec(double)>& pos,
                                          double tremor, test::Random& rng,
                                          const std::function<int(double)>& grip = {}) {
  const double f1 = rng.uniform(8, 12), f2 = rng.uniform(8, 12), ph = rng.uniform(0, 6);
  std::vector<io::TrajectorySample> out;
  for (double t = 0; t <= duration; t += 1.0 / rate) {
    io::TrajectorySample s;
    s.t = t;
    s.position =
        pos(t) + tremor * Vec(std::sin(2 * std::numbers::pi * f1 * t + ph), std::sin(2 * std::numbers::pi * f2 * t),
                              std::cos(2 * std::numbers::pi * f1 * t));
    s.grip = grip ? grip(t) : 0;
    out.push_back(s);
  }
  return out;
}

double smooth01(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

TEST(SkillEvents, ClustersAtKnownStopsForAnyRateAndTremor) {
  test::Random rng(81);
  const Thresholds th;
  for (int c = 0; c < 40; ++c) {
    // Moves of 30-60 mm separated by stops of 0.4-1.0 s at known times.
    std::vector<double> stop_at, stop_len;
    std::vector<Vec> pts{Vec::Zero()};
    double t = 0.5;
    std::vector<std::array<double, 2>> moves;
    for (int k = 0; k < 3; ++k) {
      const double d = rng.uniform(0.8, 1.5);
      moves.push_back({t, t + d});
      pts.push_back(pts.back() + rng.uniform(30, 60) * rng.unitVector());
      t += d;
      stop_at.push_back(t);
      stop_len.push_back(rng.uniform(0.4, 1.0));
      t += stop_len.back();
    }
    auto pos = [&](double tt) {
      Vec p = pts[0];
      for (std::size_t k = 0; k < moves.size(); ++k)
        if (tt >= moves[k][0])
          p = pts[k] + smooth01((tt - moves[k][0]) / (moves[k][1] - moves[k][0])) * (pts[k + 1] - pts[k]);
      return p;
    };
    const double rate = std::array{100.0, 250.0, 1000.0}[c % 3];
    const Signal s = resampleTrack(1, sampled(rate, t, pos, rng.uniform(0.1, 0.5), rng), th);
    const std::vector<Event> clusters = movementClusters(s, th);
    // One cluster per stop (plus the initial rest); each arrives shortly before the stop.
    for (double at : stop_at) {
      int found = 0;
      for (const Event& e : clusters) found += e.t >= at - 0.4 && e.t <= at + 0.05;
      EXPECT_EQ(found, 1) << "stop at " << at << " rate " << rate;
    }
    EXPECT_EQ(clusters.size(), stop_at.size() + 1);
  }
}

TEST(SkillEvents, GripChangesAtTheirTimes) {
  test::Random rng(82);
  const Thresholds th;
  for (int c = 0; c < 20; ++c) {
    const double a = rng.uniform(0.5, 2), b = a + rng.uniform(0.2, 2);
    const double rate = rng.uniform(100, 1000);
    const Signal s = resampleTrack(
        1,
        sampled(
            rate, b + 1, [](double) { return Vec::Zero(); }, 0.2, rng, [&](double t) { return t >= a && t < b; }),
        th);
    const std::vector<Event> g = gripChanges(s);
    ASSERT_EQ(g.size(), 2U);
    EXPECT_EQ(g[0].type, EventType::kGripClose);
    EXPECT_NEAR(g[0].t, a, 1.0 / rate + th.resample_dt_s);
    EXPECT_EQ(g[1].type, EventType::kGripOpen);
    EXPECT_NEAR(g[1].t, b, 1.0 / rate + th.resample_dt_s);
  }
}

TEST(SkillEvents, TurningPointsAtTheExtremaOfTheDirectionAngle) {
  // x = v t, y = A sin(k x): the angle to +y is extreme where the slope is extreme, at x = n pi / k.
  test::Random rng(83);
  const Thresholds th;
  for (int c = 0; c < 20; ++c) {
    const double amp = rng.uniform(8, 15), wave = rng.uniform(60, 90), speed = rng.uniform(20, 40);
    const double k = 2 * std::numbers::pi / wave;
    const double duration = 2.6 * wave / speed;
    auto pos = [&](double t) { return Vec(speed * t, amp * std::sin(k * speed * t), 0.0); };
    const Signal s = resampleTrack(1, sampled(std::array{100.0, 400.0, 1000.0}[c % 3], duration, pos, 0.3, rng), th);
    const std::vector<Event> tp = turningPoints(s, Vec::UnitY(), th);
    // Interior extrema at x = wave/2, wave, 3 wave/2, 2 wave (x = 0 lacks its run before).
    std::vector<double> expected;
    for (double x = wave / 2; x < speed * duration - 25.0; x += wave / 2) expected.push_back(x / speed);
    ASSERT_EQ(tp.size(), expected.size()) << "amp " << amp << " wave " << wave;
    for (std::size_t i = 0; i < tp.size(); ++i) EXPECT_NEAR(tp[i].t * speed, expected[i] * speed, 3.0);
  }
}

TEST(SkillEvents, NoTurningPointsOnAStraightTrembledLine) {
  test::Random rng(84);
  const Thresholds th;
  for (int c = 0; c < 20; ++c) {
    const Vec dir = rng.unitVector();
    const Signal s = resampleTrack(1,
                                   sampled(
                                       500, 3, [&](double t) { return Vec(30.0 * t * dir); }, 0.5, rng),
                                   th);
    EXPECT_TRUE(turningPoints(s, Vec::UnitY(), th).empty());
  }
}

TEST(SkillEvents, SmoothingKeepsTheEventPoints) {
  test::Random rng(85);
  const Thresholds th;
  const Signal s =
      resampleTrack(1,
                    sampled(
                        200, 4, [](double t) { return Vec(10 * t, 5 * std::sin(3 * t), t * t); }, 0.3, rng),
                    th);
  for (int c = 0; c < 50; ++c) {
    const double keep = rng.uniform(0.5, 3.5);
    // Sample the spline exactly at the kept instant: n points over [0.5, keep] end there.
    const std::vector<Vec> p = smoothPath(s, 0.5, keep, {keep - 0.13, keep}, 17);
    EXPECT_LT((p.back() - s.positionAt(keep)).norm(), 1e-9);
    EXPECT_LT((p.front() - s.positionAt(0.5)).norm(), 1e-9);
  }
}

TEST(SkillFeatures, PlaneFitRecoversRandomPlanesIncludingVerticalOnes) {
  test::Random rng(86);
  for (int c = 0; c < 200; ++c) {
    const Vec n = c % 4 == 0 ? Vec(rng.uniform(-1, 1), 0, rng.uniform(-1, 1)).normalized() : rng.unitVector();
    const Vec u = n.unitOrthogonal(), v = n.cross(u);
    const double noise = rng.uniform(0, 0.5);
    std::vector<Vec> pts;
    double sum = 0;
    for (int i = 0; i < 300; ++i) {
      const double e = noise * (i % 2 ? 1 : -1);
      sum += e * e;
      pts.push_back(Vec(5, 6, 7) + rng.uniform(-30, 30) * u + rng.uniform(-30, 30) * v + e * n);
    }
    const PlaneFit f = fitPlane(pts);
    // Total least squares: the true plane is close, and no plane fits better than the fit.
    EXPECT_GT(std::abs(f.normal.dot(n)), 1 - 1e-4);
    EXPECT_LE(f.rms, std::sqrt(sum / 300) + 1e-12);
    EXPECT_GE(f.rms, 0.97 * std::sqrt(sum / 300));
  }
}

TEST(SkillFeatures, SimilarityAndAffineRecoverRandomMaps) {
  test::Random rng(87);
  for (int c = 0; c < 200; ++c) {
    std::vector<Vec> from, to_sim, to_aff;
    const double scale = rng.uniform(0.2, 3);
    const Eigen::Matrix3d r = rng.rotation().toRotationMatrix();
    const Vec t = 50 * rng.unitVector();
    Eigen::Matrix<double, 3, 4> a;
    a.setRandom();
    for (int i = 0; i < 64; ++i) {
      const Vec p(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-20, 20));
      from.push_back(p);
      to_sim.push_back(scale * r * p + t);
      to_aff.push_back(a.leftCols<3>() * p + a.col(3));
    }
    const SimilarityFit s = fitSimilarity(from, to_sim);
    EXPECT_NEAR(s.scale, scale, 1e-9);
    EXPECT_LT((s.rotation - r).norm(), 1e-9);
    EXPECT_LT((s.translation - t).norm(), 1e-7);
    EXPECT_LT(s.rms, 1e-7);
    const AffineFit f = fitAffine(from, to_aff);
    EXPECT_LT((f.map - a).norm(), 1e-9);
  }
}

TEST(SkillFeatures, WindingNumberCountsLoopsAroundAMovingCentre) {
  test::Random rng(88);
  for (int c = 0; c < 100; ++c) {
    const double loops = rng.uniform(-3, 3);
    const Vec n = rng.unitVector(), u = n.unitOrthogonal(), v = n.cross(u);
    std::vector<Vec> path, centre;
    for (int i = 0; i <= 500; ++i) {
      const double a = 2 * std::numbers::pi * loops * i / 500.0;
      const Vec m = 0.01 * i * u;  // the centre drifts
      centre.push_back(m);
      path.push_back(m + 10 * (std::cos(a) * u + std::sin(a) * v) + 3 * std::sin(a) * n);
    }
    EXPECT_NEAR(windingNumber(path, centre, n), loops, 1e-9);
  }
}

TEST(SkillFeatures, ElmanNetworkLearnsAndRoundTripsThroughJson) {
  std::vector<Vec> in, out;
  for (int i = 0; i < 64; ++i) {
    const double a = i / 10.0;
    in.push_back(Vec(10 * std::cos(a), 10 * std::sin(a), 0));
    out.push_back(Vec(-3 * std::cos(a) + 0.5 * std::sin(2 * a), -3 * std::sin(a), 1));
  }
  ElmanNetwork net(8, 5);
  const double before = [&] {
    double e = 0;
    const auto p = net.predict(in);
    for (std::size_t i = 0; i < p.size(); ++i) e += (p[i] - out[i]).squaredNorm();
    return std::sqrt(e / 64);
  }();
  const double after = net.train({in}, {out}, 300, 0.01);
  EXPECT_LT(after, 0.5 * before);
  const ElmanNetwork copy = ElmanNetwork::fromJson(net.toJson());
  const auto p1 = net.predict(in), p2 = copy.predict(in);
  for (std::size_t i = 0; i < p1.size(); ++i) EXPECT_LT((p1[i] - p2[i]).norm(), 1e-12);
}

}  // namespace
}  // namespace aramis::skill
