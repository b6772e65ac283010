#include "aramis/skill/demo_synth.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

namespace aramis::skill {

namespace {

using Vec = Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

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

// Cubic Bezier with an arc-length table.
struct Bezier {
  Vec p0, p1, p2, p3;
  std::vector<double> arc;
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
    return at(std::min(1.0, i / 400.0));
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

}  // namespace

nlohmann::json SynthDemo::truthJson() const {
  nlohmann::json j;
  j["schema"] = "aramis.synth-truth/1";
  j["valid"] = valid;
  j["expect_reason"] = expect_reason;
  nlohmann::json w = nlohmann::json::array();
  for (const TruthWindow& t : truth) w.push_back({{"tasklet", t.id.str()}, {"lo", t.lo}, {"hi", t.hi}});
  j["windows"] = w;
  return j;
}

SynthDemo synthesizeKnotDemo(const SynthOptions& o) {
  std::mt19937_64 rng(o.seed * 0x9E3779B97F4A7C15ULL + 7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  auto dur = [&](double base) { return base * (1.0 + o.speed_variation * uni(rng)); };
  auto jitter = [&](double mm) { return Vec(mm * uni(rng), mm * uni(rng), mm * uni(rng)); };

  // Geometry in the task frame (mm): right tip at the origin, left tip on +x, y up.
  const Vec R0 = Vec::Zero();
  const Vec L0(80.0 + 10 * uni(rng), 0.0, 0.0);
  const Vec W = Vec(55, 35, 0) + jitter(3.0);  // winding position of the left jaw
  const double r = 12.0 + 2.0 * uni(rng);      // winding radius
  const Vec C = W - Vec(r, 0, 0);              // first tangential contact (leftmost point of the loop)
  const double tilt = (35.0 + 10 * uni(rng)) * kPi / 180.0;
  const Vec yp(0, std::cos(tilt), std::sin(tilt));  // the sidestep's plane is spanned by x and yp
  const Vec R1 = C - (35.0 + 5 * uni(rng)) * Vec::UnitX() - 5.0 * yp;
  const Vec T = o.thread_end + jitter(3.0);  // loose thread end, held by the assistant
  const double loops = o.loops > 0 ? o.loops : 1.2 + 0.2 * (1 + uni(rng));

  Bezier side{R1, R1 + 28.0 * yp, C + 28.0 * yp, C, {}};
  side.tabulate();
  const double lb = side.length();
  const double lc = loops * 2 * kPi * r;
  auto windingPoint = [&](double s) {  // s: arc length from C along the loop
    const double phi = kPi + s / r;
    Vec p = W + r * Vec(std::cos(phi), std::sin(phi), 0.0);
    if (o.non_planar) p.z() += 7.0 * std::sin(2.0 * (phi - kPi));
    return p;
  };
  auto sideAndWind = [&](double s) {  // s in [0,1] over the whole 1.2 + 1.3 path
    const double arc = s * (lb + lc);
    return arc <= lb ? side.atLength(arc) : windingPoint(arc - lb);
  };

  double t = 0.0;
  Script right(R0 + (o.pre_grasp ? Vec(6, 8, 4) : Vec::Zero()), o.pre_grasp ? 0 : 1);
  Script left(L0, 0);
  Script assistant(T + Vec(2.0, 0, 0), 1);
  if (o.pre_grasp) {  // the surgeon is still taking hold of the needle
    right.line(0.1, 0.9, R0 + Vec(6, 8, 4), R0);
    right.grip(1.0, 1);
    t = 1.0;
  }
  t += o.idle_start_s;
  const double ts = t;
  SynthDemo demo;
  auto window = [&](int track, int index, double lo, double hi) { demo.truth.push_back({{track, index}, lo, hi}); };

  // 2.1 and 1.1.
  const double e21 = ts + dur(1.2);
  left.line(ts, e21, L0, W);
  const double s11 = ts + 0.2;
  const double e11 = s11 + dur(1.4);
  right.line(s11, e11, R0, R1);
  const double s12 = std::max(e11 + dur(0.6), e21 + 0.3);
  // 1.2 + 1.3 as one motion over arc length; with a hesitation the profile stops once inside the loop.
  const double d_side_wind = dur(1.6) + dur(3.0) * loops / 1.4;
  double hold = 0.0, h_frac = 0.0;
  if (o.hesitation) {
    hold = 0.45 + 0.15 * (1 + uni(rng));
    h_frac = (lb + (0.3 + 0.2 * (1 + uni(rng))) * 2 * kPi * r) / (lb + lc);
  }
  const double e13 = s12 + d_side_wind + hold;
  const double split = o.hesitation ? h_frac : 1.0;
  const double d1 = d_side_wind * (o.hesitation ? 0.5 + 0.5 * h_frac : 1.0);
  const double t_hold0 = s12 + d1, t_hold1 = t_hold0 + hold;
  auto profile = [=](double u) {  // time fraction of [s12, e13] -> path fraction
    const double tt = s12 + u * (e13 - s12);
    if (!o.hesitation) return minJerk(u);
    if (tt <= t_hold0) return split * minJerk((tt - s12) / d1);
    if (tt <= t_hold1) return split;
    return split + (1 - split) * minJerk((tt - t_hold1) / (e13 - t_hold1));
  };
  right.move(s12, e13, sideAndWind, profile);
  // When the path passes C (end of 1.2): invert the profile.
  const double c_frac = lb / (lb + lc);
  double lo = 0, hi = 1;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (profile(mid) < c_frac ? lo : hi) = mid;
  }
  const double tC = s12 + lo * (e13 - s12);
  // 2.2 follows 1.3 as a scaled, point-mirrored copy.
  const double k = 0.3;
  left.move(
      tC, e13, [=](double s) { return Vec(W - k * (windingPoint(s * lc) - C)); },
      [=](double u) { return (profile((tC - s12 + u * (e13 - tC)) / (e13 - s12)) - c_frac) / (1 - c_frac); });
  const Vec L2 = W - k * (windingPoint(lc) - C);
  const Vec R3 = windingPoint(lc);
  // 2.3 with the grasp; 1.4 compensates.
  const double s23 = e13 + dur(0.3);
  const double a23 = s23 + dur(1.5);
  const double c23 = a23 + 0.15;
  left.line(s23, a23, L2, T);
  if (o.toggle) {
    const double tt = s23 + (0.35 + 0.15 * (1 + uni(rng))) * (a23 - s23);
    left.grip(tt, 1);
    left.grip(tt + 0.15 + 0.05 * (1 + uni(rng)), 0);
  }
  if (!o.missing_grasp) left.grip(c23, 1);
  const Vec R4 = R3 + Vec(-16, -10, 6) + jitter(2.0);
  right.line(e13 + dur(0.4), c23 - 0.1, R3, R4);
  assistant.grip(c23 + 0.4, 0);
  assistant.line(c23 + 0.5, c23 + 1.5, T + Vec(2, 0, 0), T + Vec(2, -15, 10));
  // 1.5 / 2.4: tighten apart until the force is reached, both open together.
  const double s15 = c23 + dur(0.5);
  const double o15 = s15 + dur(1.2);
  const double fpeak = 2.0 + 0.5 * uni(rng);
  const Vec pull = Vec(-22, 4, 0).normalized();
  const Vec R5 = R4 + 22.0 * pull, T5 = T - 22.0 * pull;
  if (!o.missing_grasp) {
    right.line(s15, o15, R4, R5, [=](double u) { return Vec(-fpeak * minJerk(u) * pull); });
    left.line(s15, o15, T, T5, [=](double u) { return Vec(fpeak * minJerk(u) * pull); });
    right.grip(o15, 0);
    left.grip(o15 + 0.01, 0);
  } else {
    left.line(s15, o15, T, T5);
  }
  // 1.6: back towards the initial pose; the left hand retreats too (trailing chunk).
  const double s16 = o15 + dur(0.4);
  const double e16 = s16 + dur(1.5);
  Vec back = R0 + Vec(2, 8, 0) + jitter(2.0);  // towards the initial pose, at least 25 mm
  if ((back - R5).norm() < 25.0) back = R5 + 25.0 * (back - R5 + Vec(-1e-3, 0, 0)).normalized();
  right.line(s16, e16, R5, back);
  left.line(o15 + 0.3, o15 + 1.8, left.endOf(), L0 + Vec(-5, 10, 0));
  double t_end = std::max(e16, o15 + 1.8) + o.idle_end_s;
  if (o.truncated) t_end = s15 + 0.5 * (o15 - s15);

  // Ground truth. A motion ending in a movement cluster ends when the tip comes to rest:
  // from then on it stays within the cluster radius of its final position.
  auto rest = [](const Script& sc, double t_stop) {
    const Vec end = sc.pos(t_stop);
    double lo2 = t_stop - 3.0, hi2 = t_stop;
    for (int i = 0; i < 50; ++i) {
      const double mid = 0.5 * (lo2 + hi2);
      bool inside = true;
      for (double u = mid; u <= t_stop && inside; u += 0.005) inside = (sc.pos(u) - end).norm() <= 1.5;
      (inside ? hi2 : lo2) = mid;
    }
    return hi2;
  };
  const double r11 = rest(right, e11), r13 = rest(right, e13), r16 = rest(right, e16), r21 = rest(left, e21);
  window(1, 1, r11 - 0.5, s12 + 0.05);
  window(1, 2, tC - 0.3, tC + 0.3);
  window(1, 3, r13 - 0.5, e13 + 0.2);
  window(1, 4, c23 - 0.05, c23 + 0.05);
  window(1, 5, o15 - 0.05, o15 + 0.05);
  window(1, 6, r16 - 0.5, e16 + 0.2);
  window(2, 1, r21 - 0.5, e21 + 0.2);
  window(2, 2, r13 - 0.5, e13 + 0.2);
  window(2, 3, c23 - 0.05, c23 + 0.05);
  window(2, 4, o15 - 0.05, o15 + 0.06);
  demo.valid = !(o.missing_grasp || o.non_planar || o.truncated);
  if (o.missing_grasp) demo.expect_reason = {"2.3"};
  if (o.non_planar) demo.expect_reason = {"1.3"};
  if (o.truncated) demo.expect_reason = {"1.5", "2.4", "1.6"};

  // Orientation of frame V in the task frame: track 2's jaws along z (the winding axis).
  const Eigen::Quaterniond q1(Eigen::AngleAxisd(0.5, Vec::UnitY()));
  const Eigen::Quaterniond q2(Eigen::AngleAxisd(-kPi / 2, Vec::UnitY()));
  const Eigen::Quaterniond q3(Eigen::AngleAxisd(0.3, Vec::UnitX()));
  const Eigen::Quaterniond rot = o.rotation.normalized();
  const std::array<const Script*, 3> scripts{&right, &left, &assistant};
  const std::array<Eigen::Quaterniond, 3> quats{q1, q2, q3};
  std::vector<Tremor> tremors;
  tremors.reserve(3);
  for (int i = 0; i < 3; ++i) tremors.emplace_back(rng, o.tremor_mm);
  const double dt = 1.0 / o.rate_hz;
  const auto n = static_cast<std::size_t>(std::floor(t_end / dt)) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double tt = static_cast<double>(i) * dt;
    for (std::size_t k2 = 0; k2 < 3; ++k2) {
      io::TrajectorySample s;
      s.t = tt + o.time_offset_s;
      s.position = rot * scripts[k2]->pos(tt) + o.translation + tremors[k2].at(tt, rng);
      s.orientation = rot * quats[k2];
      s.grip = scripts[k2]->gripAt(tt);
      s.force = rot * scripts[k2]->force(tt);
      demo.recording.tracks[static_cast<int>(k2) + 1].push_back(s);
    }
  }
  for (TruthWindow& w : demo.truth) {
    w.lo += o.time_offset_s;
    w.hi += o.time_offset_s;
  }
  return demo;
}

SynthOptions synthOptionsFromJson(const nlohmann::json& j) {
  SynthOptions o;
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
  if (j.contains("thread_end")) {
    const auto v = j.at("thread_end").get<std::vector<double>>();
    if (v.size() != 3) throw std::invalid_argument("thread_end needs 3 numbers x,y,z (task frame, mm)");
    o.thread_end = Vec(v[0], v[1], v[2]);
  }
  if (j.contains("rotation")) {
    const auto q = j.at("rotation").get<std::vector<double>>();
    if (q.size() != 4) throw std::invalid_argument("rotation needs 4 numbers qw,qx,qy,qz");
    o.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  }
  if (j.contains("rpy_deg")) {
    const auto a = j.at("rpy_deg").get<std::vector<double>>();
    if (a.size() != 3) throw std::invalid_argument("rpy_deg needs 3 numbers");
    const double d = kPi / 180.0;
    o.rotation = Eigen::AngleAxisd(a[2] * d, Vec::UnitY()) * Eigen::AngleAxisd(a[1] * d, Vec::UnitZ()) *
                 Eigen::AngleAxisd(a[0] * d, Vec::UnitX());
  }
  if (j.contains("translation")) {
    const auto v = j.at("translation").get<std::vector<double>>();
    if (v.size() != 3) throw std::invalid_argument("translation needs 3 numbers");
    o.translation = Vec(v[0], v[1], v[2]);
  }
  return o;
}

}  // namespace aramis::skill
