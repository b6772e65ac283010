// A recording as a key-frame program (include/aramis/trajectory/recorded_plan.hpp): over random smooth tip
// paths (arcs of 5-60 mm radius at 5-60 mm/s, turning wrists, 100 Hz to 1 kHz samples) the interpolated program
// stays within the sagitta of its chords of the recording (the geometric bound of straight key-frame segments), every
// grip change keeps its time, and malformed recordings are refused naming the track and sample.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "aramis/trajectory/keyframe_trajectory.hpp"
#include "aramis/trajectory/recorded_plan.hpp"

namespace aramis::trajectory {
namespace {

struct Arc {
  Eigen::Vector3d center, u, v;
  double radius, speed, spin;
};

io::TrajectorySample sampleOf(const Arc& a, double t, double grip) {
  const double phi = a.speed * t / a.radius;
  io::TrajectorySample s;
  s.t = t;
  s.position = a.center + a.radius * (std::cos(phi) * a.u + std::sin(phi) * a.v);
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(a.spin * t, a.u.cross(a.v)));
  s.grip = grip;
  return s;
}

TEST(RecordedPlan, InterpolatedProgramStaysOnRandomSmoothRecordings) {
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst_ratio = 0.0, worst_rad = 0.0;
  for (int trial = 0; trial < 60; ++trial) {
    Arc a;
    a.center = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 100.0;
    a.u = Eigen::Vector3d::Random().normalized();
    a.v = a.u.unitOrthogonal();
    a.radius = 5.0 + 55.0 * u(rng);
    a.speed = 5.0 + 55.0 * u(rng);
    a.spin = 0.5 * u(rng);
    const double rate = 100.0 + 900.0 * u(rng), duration = 1.0 + 2.0 * u(rng), grip_at = 0.3 + 0.4 * duration;
    io::Recording rec;
    for (int i = 0; i * (1.0 / rate) <= duration; ++i) {
      const double t = i / rate;
      rec.tracks[1 + trial % 2].push_back(sampleOf(a, t, t >= grip_at ? 1.0 : 0.0));
    }
    const KeyFrameProgram program = keyFramesFromRecording(rec, 0.02);
    // Key-frames lie at most 20 ms plus one sample apart: a chord of that arc departs from it by its sagitta.
    const double chord_s = 0.02 + 1.0 / rate;
    const double sagitta = a.radius * (1.0 - std::cos(0.5 * a.speed * chord_s / a.radius)) + 1e-9;
    ASSERT_EQ(program.plans.size(), 1U);
    const KeyFrameTrajectory path(program.plans.front());
    const auto& samples = rec.tracks.begin()->second;
    EXPECT_EQ(path.startTime(), samples.front().t);
    EXPECT_EQ(path.endTime(), samples.back().t);
    for (const io::TrajectorySample& s : samples) {
      const PoseSample p = path.at(s.t);
      // The end segments ramp from rest (timing along the chord); away from them the tip is on the path.
      const bool interior = s.t > 0.05 && s.t < samples.back().t - 0.05;
      if (interior) {
        worst_ratio = std::max(worst_ratio, (p.position_mm - s.position).norm() / sagitta);
        worst_rad = std::max(worst_rad, p.orientation.angularDistance(s.orientation));
      }
      EXPECT_EQ(p.grip, s.grip) << "trial " << trial << " t " << s.t;
    }
  }
  EXPECT_LE(worst_ratio, 1.0) << "within the chord's sagitta of the recorded arc";
  EXPECT_LT(worst_rad, 1e-6) << "slerp between samples of a constant turn";
}

TEST(RecordedPlan, RefusesMalformedRecordingsNamingTrackAndSample) {
  EXPECT_THROW(keyFramesFromRecording(io::Recording{}), std::invalid_argument);
  io::Recording one;
  one.tracks[2].push_back({});
  try {
    keyFramesFromRecording(one);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("track 2"), std::string::npos) << e.what();
  }
  io::Recording back;
  for (double t : {0.0, 0.1, 0.1}) back.tracks[1].push_back(io::TrajectorySample{t, {}, {}, 0.0, {}});
  try {
    keyFramesFromRecording(back);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample 3"), std::string::npos) << e.what();
  }
  io::Recording ok;
  for (double t : {0.0, 0.1}) ok.tracks[1].push_back(io::TrajectorySample{t, {}, {}, 0.0, {}});
  EXPECT_THROW(keyFramesFromRecording(ok, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace aramis::trajectory
