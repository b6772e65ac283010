// Evaluation of a learned skill at new places (evaluation.hpp): the criteria of docs/skill.md "What a correct
// instantiation shows", computed from the instantiated samples.
#include "aramis/skill/evaluation.hpp"

#include "aramis/kinematics/frame.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

namespace aramis::skill {

namespace {

using Vec = Eigen::Vector3d;
using Samples = std::vector<io::TrajectorySample>;
constexpr double kTwoPi = 2.0 * kinematics::kPi;
constexpr double kStartTolMm = 1e-3, kStartTolRad = 1e-4;

std::optional<InstantiatedPrimitive> primitive(const SkillResult& r, int track, int index) {
  for (const InstantiatedPrimitive& p : r.primitives)
    if (p.id.track == track && p.id.index == index) return p;
  return std::nullopt;
}

std::size_t indexAt(const Samples& s, double t) {
  const auto it =
      std::lower_bound(s.begin(), s.end(), t, [](const io::TrajectorySample& a, double v) { return a.t < v; });
  if (it == s.end()) return s.size() - 1;
  const auto i = static_cast<std::size_t>(it - s.begin());
  return (i > 0 && t - s[i - 1].t < it->t - t) ? i - 1 : i;
}

const Samples* trackOf(const SkillResult& r, int id) {
  const auto it = r.recording.tracks.find(id);
  return it == r.recording.tracks.end() || it->second.empty() ? nullptr : &it->second;
}

CriterionResult notApplying(int id, const std::string& name, const std::string& why) {
  CriterionResult c{id, name, false, false, 0.0, 0.0, why};
  return c;
}

// 1. Every track starts at the scene's pose and grip.
CriterionResult startsAtScene(const SkillResult& r, const model::Scene& scene) {
  CriterionResult c{1, "start_pose", true, true, 0.0, kStartTolMm, ""};
  for (const auto& [id, t] : scene.tracks) {
    const Samples* s = trackOf(r, id);
    if (!s) continue;
    const io::TrajectorySample& first = s->front();
    const double dp = (first.position - t.basis_T_tip.translation()).norm();
    const double dq = first.orientation.angularDistance(Eigen::Quaterniond(t.basis_T_tip.linear()));
    c.value = std::max(c.value, dp);
    if (dp > kStartTolMm || dq > kStartTolRad || (first.grip > 0.5) != t.grip_closed || std::abs(first.t) > 1e-9) {
      c.passed = false;
      c.detail = "track " + std::to_string(id) + " starts " + std::to_string(dp) + " mm, " + std::to_string(dq) +
                 " rad from the scene's pose (grip " + std::to_string(first.grip) + ")";
    }
  }
  return c;
}

// 2. Continuity (no gap over the robot cycle) and the Cartesian speed limit.
std::vector<CriterionResult> continuity(const SkillResult& r, const CriteriaLimits& lim) {
  CriterionResult gap{2, "sample_gap_s", true, true, 0.0, lim.max_gap_s, ""};
  CriterionResult speed{2, "tip_speed_mm_s", true, true, 0.0, lim.tip_speed_max_mm_s, ""};
  for (const auto& [id, s] : r.recording.tracks)
    for (std::size_t i = 1; i < s.size(); ++i) {
      const double dt = s[i].t - s[i - 1].t;
      gap.value = std::max(gap.value, dt);
      if (dt > 0.0) speed.value = std::max(speed.value, (s[i].position - s[i - 1].position).norm() / dt);
      if ((dt <= 0.0 || dt > lim.max_gap_s + 1e-9) && gap.detail.empty())
        gap.detail =
            "track " + std::to_string(id) + " at t=" + std::to_string(s[i].t) + " s: step " + std::to_string(dt) + " s";
    }
  gap.passed = gap.detail.empty();
  speed.passed = speed.value <= lim.tip_speed_max_mm_s + 1e-9;
  return {gap, speed};
}

// 3. During 1.3 the right tip winds at least once round the left jaw axis.
CriterionResult winding(const SkillResult& r) {
  const auto w = primitive(r, 1, 3);
  const Samples* right = trackOf(r, 1);
  const Samples* left = trackOf(r, 2);
  if (!w || w->type != TaskletType::k2d || !right || !left) return notApplying(3, "winding_turns", "no 2d tasklet 1.3");
  std::vector<Vec> p, c, a;
  for (std::size_t i = 0; i < right->size() && i < left->size(); ++i)
    if ((*right)[i].t >= w->t0 && (*right)[i].t <= w->t1) {
      p.push_back((*right)[i].position);
      c.push_back((*left)[i].position);
      a.push_back((*left)[i].orientation * Vec::UnitX());
    }
  CriterionResult out{3, "winding_turns", true, false, std::abs(windingNumber(p, c, a)), 1.0, ""};
  out.passed = out.value >= 1.0;
  if (!out.passed) out.detail = "1.3 winds " + std::to_string(out.value) + " turns round the left jaw";
  return out;
}

// 4. When track 2 closes (end of 2.3) its tip lies within 3 mm of the assistant's.
CriterionResult handOver(const SkillResult& r) {
  const Samples* left = trackOf(r, 2);
  const Samples* assistant = trackOf(r, 3);
  if (!primitive(r, 2, 3) || !left || !assistant) return notApplying(4, "hand_over_mm", "no tasklet 2.3 or track 3");
  CriterionResult out{4, "hand_over_mm", true, false, std::numeric_limits<double>::infinity(), 3.0, ""};
  for (std::size_t i = 1; i < left->size(); ++i)
    if ((*left)[i].grip > 0.5 && (*left)[i - 1].grip <= 0.5) {
      const io::TrajectorySample& a = (*assistant)[indexAt(*assistant, (*left)[i].t)];
      out.value = ((*left)[i].position - a.position).norm();
      break;
    }
  out.passed = out.value <= out.limit;
  if (!out.passed) out.detail = std::isinf(out.value) ? "track 2 never closes" : "track 2 closes too far away";
  return out;
}

// 5. During 1.5 the tips move apart, and both grippers end open.
CriterionResult pullApart(const SkillResult& r) {
  const auto f = primitive(r, 1, 5);
  const Samples* right = trackOf(r, 1);
  const Samples* left = trackOf(r, 2);
  if (!f || !right || !left) return notApplying(5, "pull_apart_mm", "no tasklet 1.5");
  const std::size_t a = std::min(indexAt(*right, f->t0) + 1, right->size() - 1), b = indexAt(*right, f->t1);
  auto gap = [&](std::size_t i) {
    return ((*right)[i].position - (*left)[std::min(i, left->size() - 1)].position).norm();
  };
  CriterionResult out{5, "pull_apart_mm", true, false, gap(b) - gap(a), 1.0, ""};
  const bool open = right->back().grip < 0.5 && left->back().grip < 0.5;
  out.passed = out.value > out.limit && open;
  if (!open)
    out.detail = "a gripper ends closed";
  else if (!out.passed)
    out.detail = "the tips move apart by " + std::to_string(out.value) + " mm only";
  return out;
}

// The learned 2d primitive `k` mapped into `frame`.
std::vector<Vec> learnedPath(const nlohmann::json& k, const Eigen::Isometry3d& frame) {
  std::vector<Vec> out = learnedPath2d(k);
  for (Vec& p : out) p = frame * p;
  return out;
}

std::vector<Vec> pathDuring(const Samples& s, double t0, double t1) {
  std::vector<Vec> out;
  for (const io::TrajectorySample& x : s)
    if (x.t >= t0 - 1e-9 && x.t <= t1 + 1e-9) out.push_back(x.position);
  return out;
}

// "1.3" as a tasklet reference (a knowledge key); nothing for anything else.
std::optional<TaskletRef> refOf(const std::string& key) {
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 >= key.size() || key.size() > 12) return std::nullopt;
  for (std::size_t i = 0; i < key.size(); ++i)
    if (i != dot && (key[i] < '0' || key[i] > '9')) return std::nullopt;
  return TaskletRef{std::stoi(key.substr(0, dot)), std::stoi(key.substr(dot + 1))};
}

struct TwoD {
  std::string id;
  std::vector<Vec> learned, instantiated;
};

std::vector<TwoD> twoDs(const SkillResult& r, const nlohmann::json& knowledge) {
  std::vector<TwoD> out;
  for (const auto& [key, k] : knowledge.at("tasklets").items()) {
    if (k.value("type", "") != "2d") continue;
    const auto ref = refOf(key);
    if (!ref) continue;
    const auto p = primitive(r, ref->track, ref->index);
    const Samples* s = trackOf(r, ref->track);
    if (!p || !s) continue;
    out.push_back({key, learnedPath(k, r.basis_T_task), pathDuring(*s, p->t0, p->t1)});
  }
  return out;
}

// 6. No tip in a scene obstacle; the 2d primitives end within 2 mm of their learned end.
std::vector<CriterionResult> obstaclesAndEnds(const SkillResult& r, const model::Scene& scene,
                                              const std::vector<TwoD>& ds) {
  CriterionResult inside{6, "samples_in_obstacles", true, true, 0.0, 0.0, ""};
  for (const auto& [id, s] : r.recording.tracks)
    for (const io::TrajectorySample& x : s)
      if (scene.insideObstacle(x.position)) {
        if (inside.detail.empty()) inside.detail = "track " + std::to_string(id) + " at t=" + std::to_string(x.t);
        inside.value += 1.0;
      }
  inside.passed = inside.value == 0.0;
  CriterionResult ends{6, "2d_end_mm", !ds.empty(), true, 0.0, 2.0, ""};
  for (const TwoD& d : ds) {
    if (d.instantiated.empty() || d.learned.empty()) continue;
    const double e = (d.instantiated.back() - d.learned.back()).norm();
    if (e > ends.value) ends.value = e;
    if (e > ends.limit) ends.detail = d.id + " ends " + std::to_string(e) + " mm from its learned end";
  }
  ends.passed = ends.value <= ends.limit;
  return {inside, ends};
}

// 7. Without obstacles each 2d primitive stays within 2 mm (discrete Frechet) of the learned one.
CriterionResult shapeKept(const model::Scene& scene, const std::vector<TwoD>& ds) {
  if (!scene.obstacles.empty()) return notApplying(7, "2d_frechet_mm", "the scene has obstacles");
  if (ds.empty()) return notApplying(7, "2d_frechet_mm", "no 2d tasklet");
  CriterionResult out{7, "2d_frechet_mm", true, true, 0.0, 2.0, ""};
  for (const TwoD& d : ds) {
    const double e = d.instantiated.size() < 2 ? std::numeric_limits<double>::infinity()
                                               : frechetDistance(d.instantiated, d.learned, 0.25);
    if (e > out.value) out.value = e;
    if (e > out.limit) out.detail = d.id + ": " + std::to_string(e) + " mm";
  }
  out.passed = out.value <= out.limit;
  return out;
}

std::vector<Vec> densify(const std::vector<Vec>& pts, double step) {
  std::vector<Vec> out{pts.front()};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil((pts[i] - pts[i - 1]).norm() / step)));
    for (int k = 1; k <= n; ++k) out.emplace_back(pts[i - 1] + (pts[i] - pts[i - 1]) * (static_cast<double>(k) / n));
  }
  return out;
}

}  // namespace

double frechetDistance(const std::vector<Vec>& a_in, const std::vector<Vec>& b_in, double step) {
  if (a_in.empty() || b_in.empty()) throw std::invalid_argument("frechetDistance: an empty polyline");
  const std::vector<Vec> a = densify(a_in, step), b = densify(b_in, step);
  std::vector<double> prev(b.size()), cur(b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double d = (a[i] - b[j]).norm();
      double reach = 0.0;
      if (i == 0 && j > 0) reach = cur[j - 1];
      if (i > 0 && j == 0) reach = prev[j];
      if (i > 0 && j > 0) reach = std::min({prev[j], prev[j - 1], cur[j - 1]});
      cur[j] = std::max(reach, d);
    }
    std::swap(prev, cur);
  }
  return prev.back();
}

double windingNumber(const std::vector<Vec>& p, const std::vector<Vec>& c, const std::vector<Vec>& axis) {
  double total = 0.0, last = 0.0;
  const std::size_t n = std::min({p.size(), c.size(), axis.size()});
  for (std::size_t i = 0; i < n; ++i) {
    const Vec a = axis[i].normalized();
    const Vec ref = std::abs(a.x()) < 0.9 ? Vec::UnitX() : Vec::UnitY();
    const Vec e1 = (ref - ref.dot(a) * a).normalized(), e2 = a.cross(e1);
    const Vec d = p[i] - c[i];
    const double angle = std::atan2(d.dot(e2), d.dot(e1));
    if (i > 0) total += kinematics::wrapAngle(angle - last);
    last = angle;
  }
  return total / kTwoPi;
}

std::vector<CriterionResult> checkCriteria(const SkillResult& result, const model::Scene& scene,
                                           const nlohmann::json& knowledge, const CriteriaLimits& limits) {
  std::vector<CriterionResult> out{startsAtScene(result, scene)};
  for (CriterionResult& c : continuity(result, limits)) out.push_back(std::move(c));
  out.push_back(winding(result));
  out.push_back(handOver(result));
  out.push_back(pullApart(result));
  const std::vector<TwoD> ds = twoDs(result, knowledge);
  for (CriterionResult& c : obstaclesAndEnds(result, scene, ds)) out.push_back(std::move(c));
  out.push_back(shapeKept(scene, ds));
  return out;
}

}  // namespace aramis::skill
