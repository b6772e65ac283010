// The synthesizer's widened parameters (docs/skill.md "Synthesizer"), checked on the
// recordings it writes: the tip speed it is asked for, equal-time and jittered rows, the truth
// windows against the recorded motion at every speed and rate, the winding kept around the moving
// left tip by the scaled, rotated and flipped copies, the faults over the speed range, and the
// option checks.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "aramis/skill/demo_synth.hpp"

namespace aramis::skill {
namespace {

using Vec = Eigen::Vector3d;
const std::vector<io::TrajectorySample>& track(const SynthDemo& d, int k) { return d.recording.tracks.at(k); }

TruthWindow windowOf(const SynthDemo& d, int track_id, int index) {
  for (const TruthWindow& w : d.truth)
    if (w.id == TaskletRef{track_id, index}) return w;
  ADD_FAILURE() << "no window " << track_id << "." << index;
  return {};
}

// Noiseless speeds (mm/s) of track 1 between two times, one per sample pair.
std::vector<double> speeds(const SynthDemo& d, double from, double to) {
  std::vector<double> v;
  const auto& s = track(d, 1);
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s[i].t > from && s[i].t < to) v.push_back((s[i].position - s[i - 1].position).norm() / (s[i].t - s[i - 1].t));
  return v;
}

SynthOptions quiet(double speed, SpeedStyle style) {
  SynthOptions o;
  o.seed = 5;
  o.speed_mm_s = speed;
  o.style = style;
  o.tremor_mm = 0.0;
  o.rate_hz = 250.0;
  o.dwell_s = 0.4;
  return o;
}

TEST(SkillSynth, TheSpeedIsTheCruiseSpeedOfAConstantWindingAndTheMeanOfAMinimumJerkOne) {
  for (const double v : {8.0, 15.0, 30.0}) {
    const SynthDemo c = synthesizeKnotDemo(quiet(v, SpeedStyle::kConstant));
    // Between 1.2's end and the rest of 1.3 the constant style cruises.
    const double tC = 0.5 * (windowOf(c, 1, 2).lo + windowOf(c, 1, 2).hi);
    std::vector<double> cv = speeds(c, tC, windowOf(c, 1, 3).lo);
    ASSERT_GT(cv.size(), 10u);
    std::nth_element(cv.begin(), cv.begin() + static_cast<std::ptrdiff_t>(cv.size() / 2), cv.end());
    EXPECT_NEAR(cv[cv.size() / 2], v, 0.03 * v) << "constant at " << v;
    // A minimum-jerk motion peaks at 15/8 of its mean speed.
    const SynthDemo m = synthesizeKnotDemo(quiet(v, SpeedStyle::kMinJerk));
    const std::vector<double> mv = speeds(m, windowOf(m, 1, 1).lo, windowOf(m, 1, 3).hi);
    ASSERT_FALSE(mv.empty());
    EXPECT_NEAR(*std::max_element(mv.begin(), mv.end()), 1.875 * v, 0.06 * v) << "min-jerk at " << v;
  }
}

TEST(SkillSynth, RowsShareTheirTimeUnlessJittered) {
  SynthOptions o = quiet(20, SpeedStyle::kConstant);
  o.rate_hz = 100.0;
  const SynthDemo equal = synthesizeKnotDemo(o);
  for (int k = 2; k <= 3; ++k) {
    ASSERT_EQ(track(equal, k).size(), track(equal, 1).size());
    for (std::size_t i = 0; i < track(equal, 1).size(); ++i) ASSERT_EQ(track(equal, k)[i].t, track(equal, 1)[i].t);
  }
  o.time_jitter = 0.1;
  const SynthDemo jit = synthesizeKnotDemo(o);
  std::size_t differ = 0;
  for (int k = 1; k <= 3; ++k) {
    const auto& s = track(jit, k);
    EXPECT_EQ(s.front().t, track(jit, 1).front().t);  // the first rows share the start time
    for (std::size_t i = 1; i < s.size(); ++i) {
      EXPECT_GT(s[i].t, s[i - 1].t);
      EXPECT_LE(std::abs(s[i].t - static_cast<double>(i) / o.rate_hz), 0.1 / o.rate_hz + 1e-9);
      differ += k > 1 && i < track(jit, 1).size() && s[i].t != track(jit, 1)[i].t;
    }
  }
  EXPECT_GT(differ, track(jit, 1).size());
}

// From `from` on: when the noiseless tip first comes to a stop (under 0.5 mm/s) and when it moves on.
std::pair<double, double> stopAndGo(const std::vector<io::TrajectorySample>& s, double from) {
  double stop = std::nan("");
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s[i].t < from) continue;
    const double v = (s[i].position - s[i - 1].position).norm() / (s[i].t - s[i - 1].t);
    if (std::isnan(stop) && v < 0.5) stop = s[i].t;
    if (!std::isnan(stop) && v > 0.5) return {stop, s[i].t};
  }
  return {stop, s.back().t};
}

TEST(SkillSynth, ClusterAndGripWindowsHoldTheMotionAtEverySpeedAndRate) {
  for (const double v : {8.0, 13.0, 22.0, 30.0})
    for (const double rate : {30.0, 1000.0}) {
      SynthOptions o = quiet(v, v > 20 ? SpeedStyle::kConstant : SpeedStyle::kMinJerk);
      o.rate_hz = rate;
      o.time_offset_s = 100.0;
      const SynthDemo d = synthesizeKnotDemo(o);
      const std::string ctx = std::to_string(v) + " mm/s, " + std::to_string(rate) + " Hz";
      // A cluster end's window holds the stop and the whole rest up to the next motion.
      for (const auto& [k, i] : {std::pair{1, 1}, std::pair{1, 3}, std::pair{2, 1}}) {
        const TruthWindow w = windowOf(d, k, i);
        const auto [stop, go] = stopAndGo(track(d, k), w.lo - 0.3);
        EXPECT_TRUE(stop >= w.lo && stop <= w.hi && go <= w.hi)
            << ctx << ": " << w.id.str() << " stops at " << stop << ", moves on at " << go << ", window [" << w.lo
            << ", " << w.hi << "]";
      }
      // The left gripper's close (2.3) lies in its window at the first sample that shows it.
      const auto& left = track(d, 2);
      double closed = std::nan("");
      for (std::size_t j = 1; j < left.size() && std::isnan(closed); ++j)
        if (left[j].grip == 1 && left[j - 1].grip == 0) closed = left[j].t;
      EXPECT_TRUE(closed >= windowOf(d, 2, 3).lo && closed <= windowOf(d, 2, 3).hi) << ctx << ": close " << closed;
    }
}

// Winding of track 1 around track 2 in the winding plane (task frame z, identity rotation) between
// two times, from the recording.
double relativeLoops(const SynthDemo& d, double from, double to) {
  double turned = 0.0;
  Vec prev = Vec::Zero();
  for (std::size_t i = 0; i < track(d, 1).size(); ++i) {
    if (track(d, 1)[i].t < from || track(d, 1)[i].t > to) continue;
    const Vec r = track(d, 1)[i].position - track(d, 2)[i].position;
    if (prev != Vec::Zero())
      turned += std::atan2(prev.x() * r.y() - prev.y() * r.x(), prev.x() * r.x() + prev.y() * r.y());
    prev = r;
  }
  return std::abs(turned) / (2 * std::numbers::pi);
}

// Around the moving left tip the right tip winds as often as around W, to within a tenth of a loop
// (the copy and the drift move the centre), for every copy the sweep draws.
TEST(SkillSynth, CopiesOfTheWindingScaledRotatedOrFlippedStillWindAroundTheLeftTip) {
  for (const double k : {0.3, 0.5, 0.7})
    for (const double rot : {-15.0, 0.0, 15.0})
      for (const bool flip : {false, true}) {
        if (flip && k > 0.5) continue;  // a reflected copy above half size can leave the loop (docs/skill.md)
        SynthOptions o = quiet(15, SpeedStyle::kConstant);
        o.loops = 1.05;
        o.radius_mm = 6.0;
        o.sync_scale = k;
        o.sync_rotation_deg = rot;
        o.sync_flip = flip;
        o.left_drift_mm = 3.0;
        const SynthDemo d = synthesizeKnotDemo(o);
        const double tC = 0.5 * (windowOf(d, 1, 2).lo + windowOf(d, 1, 2).hi);
        // From passing C to 0.3 s into the 0.4 s rest after 1.3.
        EXPECT_NEAR(relativeLoops(d, tC, windowOf(d, 1, 3).lo + 0.8), o.loops, 0.1)
            << "scale " << k << " rotation " << rot << (flip ? " flipped" : "");
      }
}

int gripChanges(const std::vector<io::TrajectorySample>& s, int to) {
  int n = 0;
  for (std::size_t i = 1; i < s.size(); ++i) n += s[i].grip == to && s[i - 1].grip != to;
  return n;
}

// Longest stretch (s) in [from, to] over which the noiseless tip moves under 0.5 mm/s.
double longestStop(const std::vector<io::TrajectorySample>& s, double from, double to) {
  double best = 0.0, start = std::nan("");
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s[i].t < from || s[i].t > to) continue;
    const bool still = (s[i].position - s[i - 1].position).norm() / (s[i].t - s[i - 1].t) < 0.5;
    if (still && std::isnan(start)) start = s[i].t;
    if (!still) start = std::nan("");
    if (!std::isnan(start)) best = std::max(best, s[i].t - start);
  }
  return best;
}

// RMS distance of track 1's points in [from, to] from their total-least-squares plane.
double planeRms(const std::vector<io::TrajectorySample>& s, double from, double to) {
  std::vector<Vec> p;
  for (const io::TrajectorySample& x : s)
    if (x.t >= from && x.t <= to) p.push_back(x.position);
  Vec c = Vec::Zero();
  for (const Vec& v : p) c += v / static_cast<double>(p.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec& v : p) cov += (v - c) * (v - c).transpose() / static_cast<double>(p.size());
  return std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues()(0)));
}

// Every fault is still that fault at the slow and the fast end of the speed range, in both styles.
TEST(SkillSynth, FaultsHoldOverTheWholeSpeedRange) {
  for (const double v : {8.0, 30.0})
    for (const SpeedStyle style : {SpeedStyle::kMinJerk, SpeedStyle::kConstant}) {
      const std::string ctx = std::to_string(v) + " mm/s" + (style == SpeedStyle::kConstant ? " constant" : "");
      SynthOptions o = quiet(v, style);
      o.missing_grasp = true;
      EXPECT_EQ(gripChanges(track(synthesizeKnotDemo(o), 2), 1), 0) << ctx;
      o = quiet(v, style);
      o.toggle = true;
      EXPECT_EQ(gripChanges(track(synthesizeKnotDemo(o), 2), 1), 2) << ctx;
      o = quiet(v, style);
      o.truncated = o.truncate_in_grasp = true;
      SynthDemo d = synthesizeKnotDemo(o);
      EXPECT_LT(track(d, 2).back().t, windowOf(d, 2, 3).lo) << ctx << ": ends before the close";
      o = quiet(v, style);
      o.hesitation = true;
      o.hesitation_s = 0.35;
      d = synthesizeKnotDemo(o);
      EXPECT_GE(longestStop(track(d, 1), windowOf(d, 1, 2).hi, windowOf(d, 1, 3).lo), 0.3) << ctx;
      o = quiet(v, style);
      o.non_planar = true;
      d = synthesizeKnotDemo(o);
      const double tC = 0.5 * (windowOf(d, 1, 2).lo + windowOf(d, 1, 2).hi);
      EXPECT_GT(planeRms(track(d, 1), tC, windowOf(d, 1, 3).lo + 0.5), 2.0) << ctx;
    }
}

TEST(SkillSynth, OptionsOutsideTheirRangesAreRefused) {
  for (const char* bad : {R"({"sync_scale": 1.2})", R"({"style": "wobbly"})", R"({"time_jitter": 0.7})",
                          R"({"speed": -3})", R"({"radius": 1})"})
    EXPECT_THROW(synthOptionsFromJson(nlohmann::json::parse(bad)), std::invalid_argument) << bad;
  const SynthOptions o = synthOptionsFromJson(
      nlohmann::json::parse(R"({"speed": 12, "style": "constant", "sync_flip": true, "truncated_grasp": true})"));
  EXPECT_EQ(o.speed_mm_s, 12.0);
  EXPECT_EQ(o.style, SpeedStyle::kConstant);
  EXPECT_TRUE(o.sync_flip && o.truncated && o.truncate_in_grasp);
}

}  // namespace
}  // namespace aramis::skill
