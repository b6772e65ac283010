#include "aramis/skill/demo_synth.hpp"

#include "aramis/kinematics/frame.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>

namespace aramis::skill {

namespace {

using Vec = Eigen::Vector3d;
using kinematics::kPi;

double minJerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

// One track as a script: motion segments (path over a time profile), grip changes, forces.
struct Segment {
  double t0, t1;
  std::function<Vec(double)> path;                  // s in [0,1] -> position
  std::function<double(double)> profile = minJerk;  // time fraction -> path parameter
  std::function<Vec(double)> force;                 // time fraction -> force (empty: none)
};

class Script {
 public:
  explicit Script(Vec start, int grip) : start_(std::move(start)), grip0_(grip) {}
  void move(double t0, double t1, std::function<Vec(double)> path, std::function<double(double)> profile = minJerk,
            std::function<Vec(double)> force = {}) {
    segs_.push_back({t0, t1, std::move(path), std::move(profile), std::move(force)});
  }
  void line(double t0, double t1, const Vec& a, const Vec& b, std::function<Vec(double)> force = {}) {
    move(
        t0, t1, [a, b](double s) { return Vec(a + s * (b - a)); }, minJerk, std::move(force));
  }
  void grip(double t, int state) { grips_.emplace_back(t, state); }
  Vec pos(double t) const {
    Vec p = start_;
    for (const Segment& s : segs_) {
      if (t < s.t0) break;
      p = s.path(s.profile(std::min(1.0, (t - s.t0) / (s.t1 - s.t0))));
    }
    return p;
  }
  Vec force(double t) const {
    for (const Segment& s : segs_)
      if (t >= s.t0 && t < s.t1 && s.force) return s.force((t - s.t0) / (s.t1 - s.t0));
    return Vec::Zero();
  }
  int gripAt(double t) const {
    int g = grip0_;
    for (const auto& [tc, state] : grips_)
      if (t >= tc) g = state;
    return g;
  }
  Vec endOf() const { return segs_.empty() ? start_ : segs_.back().path(1.0); }

 private:
  Vec start_;
  int grip0_;
  std::vector<Segment> segs_;
  std::vector<std::pair<double, int>> grips_;
};

// Cubic Bezier with an arc-length table. The original lookup steps to the table entry at or after s
// (0.15 mm steps: visible as speed spikes at slow speeds and high rates); `smooth` interpolates
// between entries instead (used with the widened motion, so the defaults keep their recordings).
struct Bezier {
  Vec p0, p1, p2, p3;
  std::vector<double> arc;
  bool smooth = false;
  Vec at(double u) const {
    const double v = 1 - u;
    return v * v * v * p0 + 3 * v * v * u * p1 + 3 * v * u * u * p2 + u * u * u * p3;
  }
  void tabulate() {
    arc.assign(1, 0.0);
    for (int i = 1; i <= 400; ++i) arc.push_back(arc.back() + (at(i / 400.0) - at((i - 1) / 400.0)).norm());
  }
  double length() const { return arc.back(); }
  Vec atLength(double s) const {
    const auto it = std::lower_bound(arc.begin(), arc.end(), s);
    const auto i = static_cast<double>(std::max<std::ptrdiff_t>(0, it - arc.begin()));
    if (!smooth || it == arc.begin() || it == arc.end()) return at(std::min(1.0, i / 400.0));
    const double a0 = *(it - 1), a1 = *it;
    return at((i - 1.0 + (a1 > a0 ? (s - a0) / (a1 - a0) : 1.0)) / 400.0);
  }
};

class Tremor {
 public:
  Tremor(std::mt19937_64& rng, double amplitude) : noise_(amplitude * 0.1) {
    std::uniform_real_distribution<double> f(8.0, 12.0), ph(0.0, 2 * kPi), a(0.5, 1.0);
    for (auto& c : comps_) c = {f(rng), ph(rng), amplitude * a(rng) / std::sqrt(2.0)};
  }
  Vec at(double t, std::mt19937_64& rng) {
    Vec v;
    for (int axis = 0; axis < 3; ++axis) {
      double s = 0;
      for (int k = 0; k < 2; ++k) {
        const auto& c = comps_[2 * static_cast<std::size_t>(axis) + static_cast<std::size_t>(k)];
        s += c[2] * std::sin(2 * kPi * c[0] * t + c[1]);
      }
      v[axis] = s + (noise_ > 0 ? std::normal_distribution<double>(0.0, noise_)(rng) : 0.0);
    }
    return v;
  }

 private:
  double noise_;
  std::array<std::array<double, 3>, 6> comps_{};
};

// Arc length over time of a motion from rest to rest along a path of given length: one minimum-jerk motion whose mean
// speed is `speed`, or a constant cruise at `speed` with 0.3 s smooth ramps (the speed follows 3u^2 - 2u^3 in a ramp).
// An optional stop at arc `stop_at` holds for `hold` seconds.
class ArcMotion {
 public:
  ArcMotion(double length, double speed, SpeedStyle style, double stop_at = -1.0, double hold = 0.0)
      : speed_(speed), style_(style) {
    if (stop_at <= 0.0 || stop_at >= length) {
      pieces_.push_back({0.0, duration(length), 0.0, length});
      return;
    }
    pieces_.push_back({0.0, duration(stop_at), 0.0, stop_at});
    const double t1 = pieces_.back().t1 + hold;
    pieces_.push_back({t1, t1 + duration(length - stop_at), stop_at, length});
  }
  double duration(double length) const {
    return style_ == SpeedStyle::kMinJerk ? length / speed_ : length / speed_ + ramp(length);
  }
  double end() const { return pieces_.back().t1; }
  double length() const { return pieces_.back().a1; }
  double at(double t) const {  // arc length at time t (from the motion's start)
    for (std::size_t i = 0; i < pieces_.size(); ++i) {
      const Piece& p = pieces_[i];
      if (t <= p.t0) return p.a0;
      if (t <= p.t1) return p.a0 + along(p, t - p.t0);
    }
    return length();
  }
  // Path fraction over time fraction, for Script::move over [t0, t0 + end()].
  std::function<double(double)> profile() const {
    return [m = *this](double u) { return m.at(u * m.end()) / m.length(); };
  }

 private:
  struct Piece {
    double t0, t1, a0, a1;
  };
  double ramp(double length) const { return std::min(0.3, length / speed_); }
  double along(const Piece& p, double x) const {
    const double len = p.a1 - p.a0, d = p.t1 - p.t0;
    if (style_ == SpeedStyle::kMinJerk) return len * minJerk(x / d);
    const double tau = ramp(len), v = len / (d - tau);  // v: the cruise speed (= speed_)
    auto rise = [&](double u) { return v * tau * (u * u * u - 0.5 * u * u * u * u); };
    if (x < tau) return rise(x / tau);
    if (x > d - tau) return len - rise((d - x) / tau);
    return 0.5 * v * tau + v * (x - tau);
  }
  std::vector<Piece> pieces_;
  double speed_;
  SpeedStyle style_;
};

// Time from which the tip stays within the cluster radius (1.5 mm) of where it is at t_stop.
double restTime(const Script& sc, double t_stop) {
  const Vec end = sc.pos(t_stop);
  double lo = t_stop - 3.0, hi = t_stop;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    bool inside = true;
    for (double u = mid; u <= t_stop && inside; u += 0.005) inside = (sc.pos(u) - end).norm() <= 1.5;
    (inside ? hi : lo) = mid;
  }
  return hi;
}

// First time after t_stop when the tip is more than the cluster radius from where it is at t_stop (the departure from
// that rest), or t_end.
double departureTime(const Script& sc, double t_stop, double t_end) {
  const Vec end = sc.pos(t_stop);
  for (double u = t_stop; u < t_end; u += 0.005)
    if ((sc.pos(u) - end).norm() > 1.5) return u;
  return t_end;
}

double speedAt(const Script& sc, double t) { return (sc.pos(t + 0.005) - sc.pos(t - 0.005)).norm() / 0.01; }

void checkOptions(const SynthOptions& o) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(what);
  };
  need(o.rate_hz > 0.0, "rate must be positive");
  need(o.speed_mm_s == 0.0 || (o.speed_mm_s >= 2.0 && o.speed_mm_s <= 200.0), "speed must be 0 or 2..200 mm/s");
  need(o.sync_scale > 0.0 && o.sync_scale < 1.0, "sync_scale must lie in (0, 1)");
  need(std::abs(o.sync_rotation_deg) <= 90.0, "sync_rotation_deg must lie in -90..90");
  need(o.time_jitter >= 0.0 && o.time_jitter <= 0.45, "time_jitter must lie in 0..0.45 (of the period)");
  need(o.dwell_s >= 0.0 && o.dwell_s <= 5.0, "dwell must lie in 0..5 s");
  need(o.radius_mm == 0.0 || (o.radius_mm >= 3.0 && o.radius_mm <= 30.0), "radius must be 0 or 3..30 mm");
  need(o.side_tilt_deg == 0.0 || (o.side_tilt_deg >= 10.0 && o.side_tilt_deg <= 80.0),
       "side_tilt_deg must be 0 or 10..80");
  need(o.loops >= 0.0 && o.loops <= 3.0, "loops must lie in 0..3");
  need(o.hesitation_s >= 0.0 && o.hesitation_s <= 5.0, "hesitation_s must lie in 0..5 s");
  need(o.left_drift_mm >= 0.0 && o.left_drift_mm <= 10.0, "left_drift must lie in 0..10 mm");
}

// Builds one demonstration step by step. The random draws of the original synthesizer come from `rng` in their original
// order whatever the options (an option given overrides the drawn value), so the defaults reproduce the earlier
// demonstrations; draws that only the widened options need come from `rng2`.
class KnotBuilder {
 public:
  explicit KnotBuilder(const SynthOptions& o)
      : o_(o),
        rng_(o.seed * 0x9E3779B97F4A7C15ULL + 7),
        rng2_(o.seed * 0xD1B54A32D192ED03ULL + 11),
        right_(R0 + (o.pre_grasp ? Vec(6, 8, 4) : Vec::Zero()), o.pre_grasp ? 0 : 1),
        left_(Vec::Zero(), 0),
        assistant_(Vec::Zero(), 1) {}

  SynthDemo build() {
    geometry();
    reachAndPull();
    sideAndWind();
    grasp();
    tighten();
    returnAndEnd();
    truth();
    figures();
    sample();
    return std::move(demo_);
  }

 private:
  double uni() { return uni_(rng_); }
  double dur(double base) { return base * (1.0 + o_.speed_variation * uni()); }
  Vec jitter(double mm) { return Vec(mm * uni(), mm * uni(), mm * uni()); }
  double gap(double drawn) const { return o_.dwell_s > 0 ? o_.dwell_s : drawn; }
  double moveTime(double drawn, double length) const { return o_.speed_mm_s > 0 ? length / o_.speed_mm_s : drawn; }
  void window(int track, int index, double lo, double hi) { demo_.truth.push_back({{track, index}, lo, hi}); }
  Vec windingPoint(double s) const {  // s: arc length from C along the loop
    const double phi = kPi + s / r_;
    Vec p = W_ + r_ * Vec(std::cos(phi), std::sin(phi), 0.0);
    if (o_.non_planar) p.z() += 7.0 * std::sin(2.0 * (phi - kPi));
    return p;
  }

  // Geometry in the task frame (mm): right tip at the origin, left tip on +x, y up.
  void geometry() {
    L0_ = Vec(80.0 + 10 * uni(), 0.0, 0.0);
    W_ = Vec(55, 35, 0) + jitter(3.0);  // winding position of the left jaw
    r_ = 12.0 + 2.0 * uni();            // winding radius
    if (o_.radius_mm > 0) r_ = o_.radius_mm;
    C_ = W_ - Vec(r_, 0, 0);  // first tangential contact (leftmost point of the loop)
    double tilt = kinematics::deg2rad(35.0 + 10 * uni());
    if (o_.side_tilt_deg > 0) tilt = kinematics::deg2rad(o_.side_tilt_deg);
    const Vec yp(0, std::cos(tilt), std::sin(tilt));  // the sidestep's plane is spanned by x and yp
    R1_ = C_ - (35.0 + 5 * uni()) * Vec::UnitX() - 5.0 * yp;
    T_ = o_.thread_end + jitter(3.0);  // loose thread end, held by the assistant
    loops_ = o_.loops > 0 ? o_.loops : 1.2 + 0.2 * (1 + uni());
    side_ = Bezier{R1_, R1_ + 28.0 * yp, C_ + 28.0 * yp, C_, {}, o_.speed_mm_s > 0};
    side_.tabulate();
    lb_ = side_.length();
    lc_ = loops_ * 2 * kPi * r_;
    left_ = Script(L0_, 0);
    assistant_ = Script(T_ + Vec(2.0, 0, 0), 1);
  }

  // 2.1 to the winding position and 1.1 pulling, after the idle start (and the pre-grasp chunk).
  void reachAndPull() {
    double t = 0.0;
    if (o_.pre_grasp) {  // the surgeon is still taking hold of the needle
      right_.line(0.1, 0.9, R0 + Vec(6, 8, 4), R0);
      right_.grip(1.0, 1);
      t = 1.0;
    }
    const double ts = t + o_.idle_start_s;
    e21_ = ts + moveTime(dur(1.2), (W_ - L0_).norm());
    left_.line(ts, e21_, L0_, W_);
    const double s11 = ts + 0.2;
    e11_ = s11 + moveTime(dur(1.4), R1_.norm());
    right_.line(s11, e11_, R0, R1_);
    s12_ = std::max(e11_ + gap(dur(0.6)), e21_ + 0.3);
  }

  // 1.2 + 1.3 as one motion over arc length; with a hesitation it stops once inside the loop.
  void sideAndWind() {
    const double total = lb_ + lc_;
    const double d_side_wind = dur(1.6) + dur(3.0) * loops_ / 1.4;
    double hold = 0.0, h_frac = 0.0;
    if (o_.hesitation) {
      hold = 0.45 + 0.15 * (1 + uni());
      if (o_.hesitation_s > 0) hold = o_.hesitation_s;
      h_frac = (lb_ + (0.3 + 0.2 * (1 + uni())) * 2 * kPi * r_) / total;
    }
    if (o_.speed_mm_s > 0) {
      const ArcMotion m(total, o_.speed_mm_s, o_.style, o_.hesitation ? h_frac * total : -1.0, hold);
      e13_ = s12_ + m.end();
      profile_ = m.profile();
    } else {
      e13_ = s12_ + d_side_wind + hold;
      profile_ = legacyProfile(d_side_wind, hold, h_frac);
    }
    right_.move(
        s12_, e13_, [this, total](double s) { return pathAt(s * total); }, profile_);
    // When the path passes C (end of 1.2): invert the profile.
    c_frac_ = lb_ / total;
    double lo = 0, hi = 1;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (profile_(mid) < c_frac_ ? lo : hi) = mid;
    }
    tC_ = s12_ + lo * (e13_ - s12_);
    followWinding();
  }
  Vec pathAt(double arc) const { return arc <= lb_ ? side_.atLength(arc) : windingPoint(arc - lb_); }
  std::function<double(double)> legacyProfile(double d_side_wind, double hold, double h_frac) const {
    const double s12 = s12_, e13 = e13_;
    const bool hes = o_.hesitation;
    const double split = hes ? h_frac : 1.0;
    const double d1 = d_side_wind * (hes ? 0.5 + 0.5 * h_frac : 1.0);
    const double t_hold0 = s12 + d1, t_hold1 = t_hold0 + hold;
    return [=](double u) {  // time fraction of [s12, e13] -> path fraction
      const double tt = s12 + u * (e13 - s12);
      if (!hes) return minJerk(u);
      if (tt <= t_hold0) return split * minJerk((tt - s12) / d1);
      if (tt <= t_hold1) return split;
      return split + (1 - split) * minJerk((tt - t_hold1) / (e13 - t_hold1));
    };
  }

  // 2.2 follows 1.3 as a scaled copy, point-mirrored (or reflected) and rotated in the winding plane; the left tip may
  // drift besides.
  void followWinding() {
    const double k = o_.sync_scale;
    Eigen::Matrix3d mirror = -Eigen::Matrix3d::Identity();  // point mirror (in the winding plane and along z)
    if (o_.sync_flip) mirror(1, 1) = 1.0;                   // reflection about the plane's y axis instead
    const Eigen::Matrix3d M = Eigen::AngleAxisd(kinematics::deg2rad(o_.sync_rotation_deg), Vec::UnitZ()) * mirror;
    Vec drift = Vec::Zero();
    if (o_.left_drift_mm > 0) {
      const double a = std::uniform_real_distribution<double>(0.0, 2 * kPi)(rng2_);
      drift = o_.left_drift_mm * Vec(std::cos(a), std::sin(a), 0.0);
    }
    const double s12 = s12_, e13 = e13_, tC = tC_, c_frac = c_frac_, lc = lc_;
    const Vec W = W_, C = C_;
    const auto profile = profile_;
    left_.move(
        tC, e13,
        [this, k, M, W, C, lc, drift](double s) {
          return Vec(W + k * (M * (windingPoint(s * lc) - C)) + drift * minJerk(s));
        },
        [=](double u) { return (profile((tC - s12 + u * (e13 - tC)) / (e13 - s12)) - c_frac) / (1 - c_frac); });
  }

  // 2.3 with the grasp; 1.4 compensates and ends just before the close.
  void grasp() {
    const Vec L2 = left_.endOf();
    R3_ = windingPoint(lc_);
    s23_ = e13_ + gap(dur(0.3));
    a23_ = s23_ + moveTime(dur(1.5), (T_ - L2).norm());
    c23_ = a23_ + 0.15;
    left_.line(s23_, a23_, L2, T_);
    if (o_.toggle) {
      const double tt = s23_ + (0.35 + 0.15 * (1 + uni())) * (a23_ - s23_);
      left_.grip(tt, 1);
      left_.grip(tt + 0.15 + 0.05 * (1 + uni()), 0);
    }
    if (!o_.missing_grasp) left_.grip(c23_, 1);
    R4_ = R3_ + Vec(-16, -10, 6) + jitter(2.0);
    const double s14 = e13_ + gap(dur(0.4)), e14 = c23_ - 0.1;
    if (o_.speed_mm_s > 0) {  // 1.4 starts with 2.3 (1.4 = 2.3) and, being shorter, rests before the close
      const double len = (R4_ - R3_).norm();
      const ArcMotion m(len, o_.speed_mm_s, o_.style);
      const Vec a = R3_, b = R4_;
      right_.move(
          s23_, std::min(s23_ + m.end(), e14), [a, b](double s) { return Vec(a + s * (b - a)); }, m.profile());
    } else {
      right_.line(s14, e14, R3_, R4_);
    }
    assistant_.grip(c23_ + 0.4, 0);
    assistant_.line(c23_ + 0.5, c23_ + 1.5, T_ + Vec(2, 0, 0), T_ + Vec(2, -15, 10));
  }

  // 1.5 / 2.4: tighten apart until the force is reached, both open together.
  void tighten() {
    s15_ = c23_ + gap(dur(0.5));
    o15_ = s15_ + dur(1.2);
    const double fpeak = 2.0 + 0.5 * uni();
    const Vec pull = Vec(-22, 4, 0).normalized();
    R5_ = R4_ + 22.0 * pull;
    const Vec T5 = T_ - 22.0 * pull;
    if (!o_.missing_grasp) {
      right_.line(s15_, o15_, R4_, R5_, [=](double u) { return Vec(-fpeak * minJerk(u) * pull); });
      left_.line(s15_, o15_, T_, T5, [=](double u) { return Vec(fpeak * minJerk(u) * pull); });
      right_.grip(o15_, 0);
      left_.grip(o15_ + 0.01, 0);
    } else {
      left_.line(s15_, o15_, T_, T5);
    }
  }

  // 1.6: back towards the initial pose; the left hand retreats too (trailing chunk).
  void returnAndEnd() {
    const double s16 = o15_ + gap(dur(0.4));
    e16_ = s16 + dur(1.5);
    Vec back = R0 + Vec(2, 8, 0) + jitter(2.0);  // towards the initial pose, at least 25 mm
    if ((back - R5_).norm() < 25.0) back = R5_ + 25.0 * (back - R5_ + Vec(-1e-3, 0, 0)).normalized();
    right_.line(s16, e16_, R5_, back);
    left_.line(o15_ + 0.3, o15_ + 1.8, left_.endOf(), L0_ + Vec(-5, 10, 0));
    t_end_ = std::max(e16_, o15_ + 1.8) + o_.idle_end_s;
    if (o_.truncated) t_end_ = o_.truncate_in_grasp ? s23_ + 0.5 * (a23_ - s23_) : s15_ + 0.5 * (o15_ - s15_);
  }

  // Ground truth, from the motion. A motion ending in a movement cluster ends when the tip comes to rest (from then on
  // within the cluster radius of its final point) and the cluster lasts until the tip departs again: the end lies in
  // [rest - 0.5 s, departure + 0.4 s]. The turning point ending 1.2 lies within max(0.35 s, 5 mm / speed) of passing C
  // (its position is found on an arc-length resampling, so its time error grows as the tip slows). A grip event lies
  // within 0.05 s of the change, plus one sample period late (the first sample that shows it).
  void truth() {
    auto cluster = [&](int track, int index, const Script& sc, double t_stop) {
      window(track, index, restTime(sc, t_stop) - 0.5, departureTime(sc, t_stop, t_end_) + 0.4);
    };
    const double late = (1.0 + o_.time_jitter) / o_.rate_hz;
    const double w12 = std::max(0.35, 5.0 / std::max(speedAt(right_, tC_), 1e-3));
    cluster(1, 1, right_, e11_);
    window(1, 2, tC_ - w12, tC_ + w12);
    cluster(1, 3, right_, e13_);
    window(1, 4, c23_ - 0.05, c23_ + 0.05 + late);
    window(1, 5, o15_ - 0.05, o15_ + 0.05 + late);
    window(1, 6, restTime(right_, e16_) - 0.5, t_end_ + 0.5);
    cluster(2, 1, left_, e21_);
    demo_.truth.push_back({{2, 2}, demo_.truth[2].lo, demo_.truth[2].hi});  // synced with the end of 1.3
    window(2, 3, c23_ - 0.05, c23_ + 0.05 + late);
    window(2, 4, o15_ - 0.05, o15_ + 0.06 + late);
    demo_.valid = !(o_.missing_grasp || o_.non_planar || o_.truncated);
    if (o_.missing_grasp) demo_.expect_reason = {"2.3"};
    if (o_.non_planar) demo_.expect_reason = {"1.3", "1.2"};  // 1.2 where the tilted loop hides the turning point
    if (o_.truncated) demo_.expect_reason = {"1.5", "2.4", "1.6"};
    if (o_.truncated && o_.truncate_in_grasp) demo_.expect_reason = {"2.3", "1.4", "1.5", "2.4", "1.6"};
  }

  void figures() {
    demo_.loops = loops_;
    demo_.contact_speed_mm_s = speedAt(right_, tC_);
    double turned = 0.0;
    Vec prev = right_.pos(tC_) - left_.pos(tC_);
    for (double t = tC_ + 0.005; t <= e13_; t += 0.005) {
      const Vec d = right_.pos(t) - left_.pos(t);
      turned += std::atan2(prev.x() * d.y() - prev.y() * d.x(), prev.x() * d.x() + prev.y() * d.y());
      prev = d;
    }
    demo_.relative_loops = std::abs(turned) / (2 * kPi);
    std::vector<double> v;
    for (double t = s12_ + 0.05; t < e13_ - 0.05; t += 0.01)
      if (const double s = speedAt(right_, t); s > 0.5) v.push_back(s);
    if (!v.empty()) {
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      demo_.winding_speed_mm_s = v[v.size() / 2];
    }
  }

  // Samples in the basis: tremor, per-track time jitter, the task frame's pose and time origin.
  void sample() {
    // Orientation of frame V in the task frame: track 2's jaws along z (the winding axis).
    const Eigen::Quaterniond q1(Eigen::AngleAxisd(0.5, Vec::UnitY()));
    const Eigen::Quaterniond q2(Eigen::AngleAxisd(-kPi / 2, Vec::UnitY()));
    const Eigen::Quaterniond q3(Eigen::AngleAxisd(0.3, Vec::UnitX()));
    const Eigen::Quaterniond rot = o_.rotation.normalized();
    const std::array<const Script*, 3> scripts{&right_, &left_, &assistant_};
    const std::array<Eigen::Quaterniond, 3> quats{q1, q2, q3};
    std::vector<Tremor> tremors;
    tremors.reserve(3);
    for (int i = 0; i < 3; ++i) tremors.emplace_back(rng_, o_.tremor_mm);
    const double dt = 1.0 / o_.rate_hz;
    const auto n = static_cast<std::size_t>(std::floor(t_end_ / dt)) + 1;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k2 = 0; k2 < 3; ++k2) {
        double tt = static_cast<double>(i) * dt;
        if (o_.time_jitter > 0 && i > 0) tt += o_.time_jitter * dt * uni_(rng2_);
        io::TrajectorySample s;
        s.t = tt + o_.time_offset_s;
        s.position = rot * scripts[k2]->pos(tt) + o_.translation + tremors[k2].at(tt, rng_);
        s.orientation = rot * quats[k2];
        s.grip = scripts[k2]->gripAt(tt);
        s.force = rot * scripts[k2]->force(tt);
        demo_.recording.tracks[static_cast<int>(k2) + 1].push_back(s);
      }
    }
    for (TruthWindow& w : demo_.truth) {
      w.lo += o_.time_offset_s;
      w.hi += o_.time_offset_s;
    }
  }

  inline static const Vec R0 = Vec::Zero();
  const SynthOptions& o_;
  std::mt19937_64 rng_, rng2_;
  std::uniform_real_distribution<double> uni_{-1.0, 1.0};
  Script right_, left_, assistant_;
  SynthDemo demo_;
  Vec L0_, W_, C_, R1_, T_, R3_, R4_, R5_;
  double r_ = 0, loops_ = 0, lb_ = 0, lc_ = 0, c_frac_ = 0;
  Bezier side_;
  std::function<double(double)> profile_;
  double e11_ = 0, e21_ = 0, s12_ = 0, tC_ = 0, e13_ = 0, s23_ = 0, a23_ = 0, c23_ = 0, s15_ = 0, o15_ = 0;
  double e16_ = 0, t_end_ = 0;
};

}  // namespace

nlohmann::json SynthDemo::truthJson() const {
  nlohmann::json j;
  j["schema"] = "aramis.synth-truth/1";
  j["valid"] = valid;
  j["expect_reason"] = expect_reason;
  nlohmann::json w = nlohmann::json::array();
  for (const TruthWindow& t : truth) w.push_back({{"tasklet", t.id.str()}, {"lo", t.lo}, {"hi", t.hi}});
  j["windows"] = w;
  j["figures"] = {{"loops", loops},
                  {"relative_loops", relative_loops},
                  {"contact_speed_mm_s", contact_speed_mm_s},
                  {"winding_speed_mm_s", winding_speed_mm_s}};
  return j;
}

SynthDemo synthesizeKnotDemo(const SynthOptions& o) {
  checkOptions(o);
  return KnotBuilder(o).build();
}

namespace {

// The numbers and flags of a synth spec (docs/skill.md "Synthesizer (demo_synth.hpp, tools/synth-demo)"); absent keys
// keep o's.
void readSynthScalars(const nlohmann::json& j, SynthOptions& o) {
  auto num = [&](const char* key, double& v) {
    if (j.contains(key)) v = j.at(key).get<double>();
  };
  auto flag = [&](const char* key, bool& v) {
    if (j.contains(key)) v = j.at(key).get<bool>();
  };
  if (j.contains("seed")) o.seed = j.at("seed").get<std::uint64_t>();
  num("rate", o.rate_hz);
  num("time_offset", o.time_offset_s);
  num("speed_variation", o.speed_variation);
  num("tremor", o.tremor_mm);
  num("idle_start", o.idle_start_s);
  num("idle_end", o.idle_end_s);
  num("loops", o.loops);
  flag("pre_grasp", o.pre_grasp);
  flag("missing_grasp", o.missing_grasp);
  flag("non_planar", o.non_planar);
  flag("truncated", o.truncated);
  flag("hesitation", o.hesitation);
  flag("toggle", o.toggle);
  bool truncated_grasp = false;
  flag("truncated_grasp", truncated_grasp);
  if (truncated_grasp) o.truncated = o.truncate_in_grasp = true;
  num("speed", o.speed_mm_s);
  num("radius", o.radius_mm);
  num("side_tilt_deg", o.side_tilt_deg);
  num("sync_scale", o.sync_scale);
  num("sync_rotation_deg", o.sync_rotation_deg);
  flag("sync_flip", o.sync_flip);
  num("left_drift", o.left_drift_mm);
  num("dwell", o.dwell_s);
  num("time_jitter", o.time_jitter);
  num("hesitation_s", o.hesitation_s);
}

// `key`'s array of exactly n numbers, or std::invalid_argument "<what>".
std::vector<double> synthNumbers(const nlohmann::json& j, const char* key, std::size_t n, const std::string& what) {
  auto v = j.at(key).get<std::vector<double>>();
  if (v.size() != n) throw std::invalid_argument(what);
  return v;
}

// The speed style, the thread's end and the task frame's pose.
void readSynthFrame(const nlohmann::json& j, SynthOptions& o) {
  if (j.contains("style")) {
    const std::string style = j.at("style").get<std::string>();
    if (style != "min-jerk" && style != "constant")
      throw std::invalid_argument("style must be min-jerk or constant, not '" + style + "'");
    o.style = style == "constant" ? SpeedStyle::kConstant : SpeedStyle::kMinJerk;
  }
  if (j.contains("thread_end")) {
    const auto v = synthNumbers(j, "thread_end", 3, "thread_end needs 3 numbers x,y,z (task frame, mm)");
    o.thread_end = Vec(v[0], v[1], v[2]);
  }
  if (j.contains("rotation")) {
    const auto q = synthNumbers(j, "rotation", 4, "rotation needs 4 numbers qw,qx,qy,qz");
    o.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  }
  if (j.contains("rpy_deg")) {
    const auto a = synthNumbers(j, "rpy_deg", 3, "rpy_deg needs 3 numbers");
    o.rotation = Eigen::AngleAxisd(kinematics::deg2rad(a[2]), Vec::UnitY()) *
                 Eigen::AngleAxisd(kinematics::deg2rad(a[1]), Vec::UnitZ()) *
                 Eigen::AngleAxisd(kinematics::deg2rad(a[0]), Vec::UnitX());
  }
  if (j.contains("translation")) {
    const auto v = synthNumbers(j, "translation", 3, "translation needs 3 numbers");
    o.translation = Vec(v[0], v[1], v[2]);
  }
}

}  // namespace

SynthOptions synthOptionsFromJson(const nlohmann::json& j) {
  SynthOptions o;
  readSynthScalars(j, o);
  readSynthFrame(j, o);
  checkOptions(o);
  return o;
}

}  // namespace aramis::skill
