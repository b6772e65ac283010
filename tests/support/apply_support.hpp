#pragma once
// Shared by the skill-apply tests: knot skills learnt from synthesized demonstrations into a SQLite knowledge
// base, new scenes (rotated, moved, with or without an obstacle on a learned 2d path), and the criteria of
// docs/skill.md "What a correct instantiation shows", computed here independently of the instantiation code
// (own task frame, own winding number, own discrete Frechet distance, own obstacle containment).
#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "aramis/fluid/grid_plane.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/model/scene.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/skill/demo_synth.hpp"
#include "aramis/skill/instantiation.hpp"
#include "aramis/skill/knowledge_base.hpp"
#include "aramis/skill/learner.hpp"
#include "aramis/storage/store.hpp"
#include "aramis/trajectory/planning_config.hpp"
#include "test_support.hpp"

namespace aramis::skill::apply_test {

namespace fs = std::filesystem;
using Vec = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

inline fs::path tempDir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("aramis_apply_" + tag + "_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

// A placement of the synthesizer's task frame in the basis where the default set-up performs the knot: the
// knot's centre at the situs centre; the rotation (a half turn about basis y, then roll 30, pitch -15 and yaw
// 300 degrees) was found by a search over rotations in 15-degree steps for which every sample of a synthesized
// demonstration is reachable by trocar and robot IK with the wrist within 45 degrees of straight (margin for the
// moved scenes) and free of collisions except contacts of an instrument's wrist with another instrument (the
// thread wound round the left jaw, the hand-over), which the knot task allows (apply.instrument_contacts).
inline Eigen::Isometry3d reachablePlacement(const aramis::model::SetUp& setup) {
  const Vec centre(45, 10, 5);
  const Eigen::Matrix3d half_turn = Eigen::Vector3d(-1, 1, -1).asDiagonal();
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(300.0 * M_PI / 180, Vec::UnitY()) * Eigen::AngleAxisd(-15.0 * M_PI / 180, Vec::UnitX()) *
       Eigen::AngleAxisd(30.0 * M_PI / 180, Vec::UnitZ()))
          .toRotationMatrix() *
      half_turn;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = r;
  out.translation() = setup.situs_center_mm - r * centre;
  return out;
}

inline SynthOptions demoOptions(std::uint64_t seed, const Eigen::Isometry3d& placement) {
  SynthOptions o;
  o.seed = seed;
  o.rate_hz = 200;
  o.rotation = Quat(placement.linear());
  o.translation = placement.translation();
  o.tremor_mm = 0.2;
  o.speed_variation = 0.1;
  o.loops = 1.6;  // the criterion asks for a full loop during 1.3 (from the contact on)
  // The assistant holds the thread end 16 mm further along the task frame's z than the synthesizer's default: its
  // shaft (from its port, about (52, 137, 18) in this placement's task frame) then leans away from the winding,
  // where at z = 18 it crossed the right shaft at the end of 1.3 in most moved scenes (docs/skill.md "Status").
  o.thread_end = Vec(40, -12, 34);
  return o;
}

// Knot skills learnt from `count` synthesized demonstrations, stored in SQLite, combined.
struct LearnedSkill {
  Task task;
  InstantiationSettings settings;
  nlohmann::json knowledge;
  std::string db_url;
  io::Recording first_demo;
};

inline LearnedSkill learnKnot(const fs::path& dir, int count) {
  LearnedSkill s;
  s.task = loadTaskNamed("knot-tying");
  s.settings = loadInstantiationSettings(s.task);
  s.db_url = "sqlite:" + (dir / "kb.sqlite").string();
  fs::remove(dir / "kb.sqlite");
  const auto store = storage::openStore(s.db_url);
  KnowledgeBase kb(*store);
  const Eigen::Isometry3d place = reachablePlacement(model::SetUp::loadNamed("default"));
  for (int i = 0; i < count; ++i) {
    const SynthDemo demo = synthesizeKnotDemo(demoOptions(100 + static_cast<std::uint64_t>(i), place));
    const LearnOutcome out = learnDemonstration(s.task, demo.recording);
    EXPECT_TRUE(out.accepted) << out.reason;
    if (!out.accepted) continue;
    kb.save(s.task, "demo" + std::to_string(i), demo.recording, out);
    if (i == 0) s.first_demo = demo.recording;
  }
  s.knowledge = kb.knowledge(s.task);
  return s;
}

// The initial condition of a demonstration as scene tracks. The assistant is programmed, not learned: its
// orientation in the demonstration is the synthesizer's constant; the scene gives it jaws along its port-to-tip
// line (the middle of its wrist range).
struct SceneSpec {
  std::map<int, Eigen::Isometry3d> poses;
  std::map<int, int> grips;
  Vec thread_end = Vec::Zero();
  nlohmann::json obstacles = nlohmann::json::array();
};

inline SceneSpec demoScene(const io::Recording& demo) {
  SceneSpec s;
  for (const auto& [id, samples] : demo.tracks) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = samples.front().orientation.toRotationMatrix();
    p.translation() = samples.front().position;
    s.poses[id] = p;
    s.grips[id] = samples.front().grip > 0.5 ? 1 : 0;
  }
  s.thread_end = s.poses.at(3).translation();
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const Vec x = (s.thread_end - setup.track(3).port_mm).normalized();
  const Vec y = (Vec::UnitY() - Vec::UnitY().dot(x) * x).normalized();
  s.poses.at(3).linear() << x, y, x.cross(y);
  return s;
}

// The scene moved rigidly: rotated by `angle` about `axis` through `pivot`, then translated.
// The default set-up whose task tracks' home postures put their tips at the scene's poses (the robot joints of the
// IK solution; the instruments' joints, 0 at home, turn the jaws and move the tip by the wrist's length).
inline aramis::model::SetUp setupWithHomesAt(const SceneSpec& scene) {
  aramis::model::SetUp s = aramis::model::SetUp::loadNamed("default");
  for (aramis::model::Track& t : s.tracks) {
    const auto it = scene.poses.find(t.id);
    if (it == scene.poses.end()) continue;
    kinematics::Transform tip = kinematics::Transform::Identity();
    tip.matrix() = it->second.matrix();
    const kinematics::ArmSolution sol = t.kinematics().solve(tip, kinematics::ArmJoints{t.home, {}});
    if (!sol.ok) throw std::runtime_error("track " + std::to_string(t.id) + ": the scene pose is out of reach");
    t.home = sol.joints.robot;
  }
  return s;
}

inline SceneSpec moved(const SceneSpec& in, const Vec& axis, double angle, const Vec& pivot, const Vec& shift) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.translate(pivot + shift);
  m.rotate(Eigen::AngleAxisd(angle, axis.normalized()));
  m.translate(-pivot);
  SceneSpec s = in;
  for (auto& [id, p] : s.poses) p = m * p;
  s.thread_end = m * in.thread_end;
  return s;
}

inline std::string writeScene(const fs::path& file, const SceneSpec& s) {
  nlohmann::json j;
  j["schema"] = "aramis.scene/1";
  for (const auto& [id, p] : s.poses) {
    const Quat q(p.linear());
    j["tracks"][std::to_string(id)] = {
        {"pose", {p.translation().x(), p.translation().y(), p.translation().z(), q.w(), q.x(), q.y(), q.z()}},
        {"grip", s.grips.at(id)}};
  }
  j["thread_end"] = {s.thread_end.x(), s.thread_end.y(), s.thread_end.z()};
  j["obstacles"] = s.obstacles;
  std::ofstream(file) << j.dump(2);
  return file.string();
}

// ---- Independent criteria ----

// The task frame of docs/skill.md "The shipped knot task", written out again: origin at track 1's start, x towards
// track 2's start, y orthogonalised towards basis up (+y).
inline Eigen::Isometry3d frameOf(const Vec& right, const Vec& left) {
  const Vec x = (left - right).normalized();
  const Vec y = (Vec::UnitY() - Vec::UnitY().dot(x) * x).normalized();
  Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
  f.linear().col(0) = x;
  f.linear().col(1) = y;
  f.linear().col(2) = x.cross(y);
  f.translation() = right;
  return f;
}

// A learned 2d primitive (knowledge JSON) mapped into a task frame.
inline std::vector<Vec> learnedPath(const nlohmann::json& k, const Eigen::Isometry3d& frame) {
  auto v = [](const nlohmann::json& j) { return Vec(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()); };
  const nlohmann::json& pl = k.at("plane");
  const Vec c = v(pl.at("centroid")), u = v(pl.at("u")), w = v(pl.at("v"));
  std::vector<Vec> out;
  for (const auto& p : k.at("path2d")) out.push_back(frame * (c + p[0].get<double>() * u + p[1].get<double>() * w));
  return out;
}

// The fluid grid of a learned 2d primitive in a scene, built like the instantiator's (docs/skill.md, step 4): the
// learned plane in the scene's task frame, square around the learned path plus the margin.
inline fluid::GridPlane gridOf(const nlohmann::json& k, const Eigen::Isometry3d& frame,
                               const InstantiationSettings& s) {
  auto v = [](const nlohmann::json& j) { return Vec(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()); };
  const nlohmann::json& pl = k.at("plane");
  const Vec c = frame * v(pl.at("centroid"));
  const Vec n = (frame.linear() * v(pl.at("normal"))).normalized();
  const Vec u = (frame.linear() * v(pl.at("u"))).normalized();
  const Vec w = (frame.linear() * v(pl.at("v"))).normalized();
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& p : k.at("path2d")) {
    const Eigen::Vector2d q(p[0].get<double>(), p[1].get<double>());
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  return fluid::GridPlane(c + mid.x() * u + mid.y() * w, n, u, (hi - lo).maxCoeff() + 2.0 * s.grid_margin_mm, s.cells);
}

// Where an instantiated path is furthest from the learned one: the distance and the fraction of the
// instantiated samples at which it is (a diagnostic for criterion 7's message).
inline std::string worstPoint(const std::vector<Vec>& inst, const std::vector<Vec>& learned) {
  double worst = 0.0;
  std::size_t at = 0;
  for (std::size_t i = 0; i < inst.size(); ++i) {
    double d = 1e300;
    for (std::size_t k = 0; k + 1 < learned.size(); ++k) {
      const Vec ab = learned[k + 1] - learned[k];
      const double u = std::clamp((inst[i] - learned[k]).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
      d = std::min(d, (inst[i] - (learned[k] + u * ab)).norm());
    }
    if (d > worst) worst = d, at = i;
  }
  return "furthest " + std::to_string(worst) + " mm from the learned path at sample " + std::to_string(at) + " of " +
         std::to_string(inst.size());
}

// Scene `i` of the 30-scene acceptance run (apply_acceptance_test.cpp), drawn from `rnd` (seed 2026) in the run's
// order, so that the scenes 0..i-1 must be drawn first: rotated up to 20 degrees about a random axis through the
// situs centre, moved up to 25 mm, every second one with a box or a sphere on a learned 2d path (1.2 or 1.3), off the
// primitives' start and end points.
inline SceneSpec acceptanceScene(const LearnedSkill& learned, const aramis::model::SetUp& setup, test::Random& rnd,
                                 int i) {
  SceneSpec spec = moved(demoScene(learned.first_demo), rnd.unitVector(), rnd.uniform(0.0, 20.0) * M_PI / 180.0,
                         setup.situs_center_mm, rnd.unitVector() * rnd.uniform(0.0, 25.0));
  if (i % 2 == 1) {
    const Eigen::Isometry3d frame = frameOf(spec.poses.at(1).translation(), spec.poses.at(2).translation());
    const std::vector<Vec> path = learnedPath(learned.knowledge.at("tasklets").at(i % 4 == 1 ? "1.2" : "1.3"), frame);
    // On the path, but not over a point where the task puts the tip (the start or end of 1.2 or 1.3: the winding
    // passes its start again after one turn): an obstacle there makes the scene infeasible (a refusal, tested in
    // apply_test.cpp). 4 mm: the box's half diagonal 2.6 mm (the sphere's radius 2 mm) plus 1.4 mm.
    auto clearOfEnds = [&](const Vec& c) {
      for (const char* id : {"1.2", "1.3"}) {
        const std::vector<Vec> p = learnedPath(learned.knowledge.at("tasklets").at(id), frame);
        if ((c - p.front()).norm() < 4.0 || (c - p.back()).norm() < 4.0) return false;
      }
      return true;
    };
    Vec c;
    do c = path[static_cast<std::size_t>(rnd.uniform(0.3, 0.6) * static_cast<double>(path.size()))];
    while (!clearOfEnds(c));
    if (i % 3 == 0)
      spec.obstacles.push_back(
          {{"type", "box"}, {"center", {c.x(), c.y(), c.z()}}, {"half", {1.5, 1.5, 1.5}}, {"q", {1.0, 0.0, 0.0, 0.0}}});
    else
      spec.obstacles.push_back({{"type", "sphere"}, {"center", {c.x(), c.y(), c.z()}}, {"radius", 2.0}});
  }
  return spec;
}

inline std::vector<Vec> densify(const std::vector<Vec>& pts, double step) {
  std::vector<Vec> out{pts.front()};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil((pts[i] - pts[i - 1]).norm() / step)));
    for (int k = 1; k <= n; ++k) out.push_back(pts[i - 1] + (pts[i] - pts[i - 1]) * (static_cast<double>(k) / n));
  }
  return out;
}

// Discrete Frechet distance (Eiter and Mannila's dynamic programme).
inline double discreteFrechet(const std::vector<Vec>& a, const std::vector<Vec>& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<double> prev(m), cur(m);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < m; ++j) {
      const double d = (a[i] - b[j]).norm();
      if (i == 0 && j == 0)
        cur[j] = d;
      else if (i == 0)
        cur[j] = std::max(cur[j - 1], d);
      else if (j == 0)
        cur[j] = std::max(prev[j], d);
      else
        cur[j] = std::max(std::min({prev[j], prev[j - 1], cur[j - 1]}), d);
    }
    std::swap(prev, cur);
  }
  return prev[m - 1];
}

// Winding number of `p` around the moving axis through `c` with direction `axis`, in the plane normal to it.
inline double windingAround(const std::vector<Vec>& p, const std::vector<Vec>& c, const std::vector<Vec>& axis) {
  double total = 0.0, last = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec a = axis[i].normalized();
    const Vec ref = std::abs(a.x()) < 0.9 ? Vec::UnitX() : Vec::UnitY();
    const Vec e1 = (ref - ref.dot(a) * a).normalized(), e2 = a.cross(e1);
    const Vec d = p[i] - c[i];
    const double ang = std::atan2(d.dot(e2), d.dot(e1));
    if (i > 0) {
      double step = ang - last;
      while (step > M_PI) step -= 2 * M_PI;
      while (step < -M_PI) step += 2 * M_PI;
      total += step;
    }
    last = ang;
  }
  return total / (2 * M_PI);
}

inline bool insideObstacle(const nlohmann::json& o, const Vec& p) {
  auto v = [](const nlohmann::json& j) { return Vec(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()); };
  if (o.at("type") == "sphere") return (p - v(o.at("center"))).norm() <= o.at("radius").get<double>();
  const auto& q = o.at("q");
  const Quat r(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
  const Vec local = r.normalized().conjugate() * (p - v(o.at("center")));
  const Vec h = v(o.at("half"));
  return std::abs(local.x()) <= h.x() && std::abs(local.y()) <= h.y() && std::abs(local.z()) <= h.z();
}

struct Span {
  double t0 = 0, t1 = 0;
};

inline Span spanOf(const std::vector<InstantiatedPrimitive>& prims, int track, int index) {
  for (const auto& p : prims)
    if (p.id.track == track && p.id.index == index) return {p.t0, p.t1};
  ADD_FAILURE() << "no primitive " << track << "." << index;
  return {};
}

// The winding number of the right tip around the left jaw axis (x_V of track 2) during 1.3 of an instantiated skill.
inline double windingDuring13(const io::Recording& rec, const std::vector<InstantiatedPrimitive>& prims) {
  const auto& right = rec.tracks.at(1);
  const auto& left = rec.tracks.at(2);
  const Span w = spanOf(prims, 1, 3);
  std::vector<Vec> p, c, a;
  for (std::size_t i = 0; i < right.size() && i < left.size(); ++i)
    if (right[i].t >= w.t0 && right[i].t <= w.t1) {
      p.push_back(right[i].position);
      c.push_back(left[i].position);
      a.push_back(left[i].orientation * Vec::UnitX());
    }
  return windingAround(p, c, a);
}

inline std::size_t indexAt(const std::vector<io::TrajectorySample>& s, double t) {
  std::size_t best = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (std::abs(s[i].t - t) < std::abs(s[best].t - t)) best = i;
  return best;
}

// Every point of "What a correct instantiation shows" on one instantiated skill.
inline void expectCorrect(const io::Recording& rec, const std::vector<InstantiatedPrimitive>& prims,
                          const SceneSpec& scene, const nlohmann::json& knowledge, const std::string& label) {
  SCOPED_TRACE(label);
  const double vmax = trajectory::PlanningConfig::loadNamed("default").tip_speed_max_mm_s;
  ASSERT_EQ(rec.tracks.size(), 3U);
  // 1. start at the scene's pose and grip; 2. continuity, robot cycle, speed limit.
  for (const auto& [id, s] : rec.tracks) {
    ASSERT_FALSE(s.empty());
    EXPECT_NEAR(s.front().t, 0.0, 1e-12);
    EXPECT_LT((s.front().position - scene.poses.at(id).translation()).norm(), 1e-6) << "track " << id;
    EXPECT_LT(s.front().orientation.angularDistance(Quat(scene.poses.at(id).linear())), 1e-6) << "track " << id;
    EXPECT_EQ(s.front().grip > 0.5 ? 1 : 0, scene.grips.at(id)) << "track " << id;
    double worst_speed = 0.0, worst_turn = 0.0, worst_dt = 0.0;
    for (std::size_t i = 1; i < s.size(); ++i) {
      const double dt = s[i].t - s[i - 1].t;
      worst_dt = std::max(worst_dt, dt);
      ASSERT_GT(dt, 0.0);
      worst_speed = std::max(worst_speed, (s[i].position - s[i - 1].position).norm() / dt);
      worst_turn = std::max(worst_turn, s[i].orientation.angularDistance(s[i - 1].orientation));
    }
    EXPECT_LE(worst_dt, 0.0071 + 1e-9) << "track " << id;
    EXPECT_LE(worst_speed, vmax) << "track " << id;
    EXPECT_LT(worst_turn, 0.05) << "track " << id << ": orientation jumps";
  }
  const auto& right = rec.tracks.at(1);
  const auto& left = rec.tracks.at(2);
  const auto& assistant = rec.tracks.at(3);
  // 3. the right tip winds at least once around the left jaw axis during 1.3.
  EXPECT_GE(std::abs(windingDuring13(rec, prims)), 1.0);
  // 4. when track 2 closes (end of 2.3) its tip is within 3 mm of the assistant's.
  {
    std::size_t close = 0;
    for (std::size_t i = 1; i < left.size() && !close; ++i)
      if (left[i].grip > 0.5 && left[i - 1].grip <= 0.5) close = i;
    ASSERT_GT(close, 0U) << "track 2 never closes";
    EXPECT_NEAR(left[close].t, spanOf(prims, 2, 3).t1, 0.0072);
    EXPECT_LE((left[close].position - assistant[close].position).norm(), 3.0);
  }
  // 5. during 1.5 / 2.4 the tips move apart and both grippers end open.
  {
    const Span f = spanOf(prims, 1, 5);
    const std::size_t a = indexAt(right, f.t0) + 1, b = indexAt(right, f.t1);  // +1: after the grasp's sample
    EXPECT_GT((right[b].position - left[b].position).norm(), (right[a].position - left[a].position).norm() + 1.0);
    EXPECT_GT(right[a].grip, 0.5);
    EXPECT_GT(left[a].grip, 0.5);
    EXPECT_LT(right.back().grip, 0.5);
    EXPECT_LT(left.back().grip, 0.5);
  }
  // 6. no tip in an obstacle; the 2d primitives end within 2 mm of their learned end in the new frame.
  const Eigen::Isometry3d frame = frameOf(scene.poses.at(1).translation(), scene.poses.at(2).translation());
  for (const auto& [id, s] : rec.tracks)
    for (const auto& sample : s)
      for (const auto& o : scene.obstacles)
        ASSERT_FALSE(insideObstacle(o, sample.position)) << "track " << id << " at t=" << sample.t;
  for (const auto& [key, k] : knowledge.at("tasklets").items()) {
    if (k.at("type") != "2d") continue;
    const int track = std::stoi(key.substr(0, key.find('.'))), index = std::stoi(key.substr(key.find('.') + 1));
    const Span sp = spanOf(prims, track, index);
    const std::vector<Vec> learned = learnedPath(k, frame);
    const auto& s = rec.tracks.at(track);
    EXPECT_LE((s[indexAt(s, sp.t1)].position - learned.back()).norm(), 2.0) << key;
    // 7. without obstacles: within 2 mm (discrete Frechet) of the learned primitive in the new frame.
    if (!scene.obstacles.empty()) continue;
    std::vector<Vec> inst;
    for (const auto& sample : s)
      if (sample.t >= sp.t0 - 1e-9 && sample.t <= sp.t1 + 1e-9) inst.push_back(sample.position);
    ASSERT_GE(inst.size(), 2U);
    EXPECT_LE(discreteFrechet(densify(inst, 0.25), densify(learned, 0.25)), 2.0)
        << key << ": " << worstPoint(inst, learned);
  }
}

}  // namespace aramis::skill::apply_test
