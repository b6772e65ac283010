// Placements of a learned task in a set-up (placement.hpp).
#include "aramis/skill/placement.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "aramis/kinematics/frame.hpp"
#include "aramis/skill/events.hpp"

namespace aramis::skill {

namespace {

using Vec = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
// An obstacle's centre keeps this far from every 2d primitive's ends: the cube's half diagonal (2.6 mm) plus
// the growth of obstacle cells (apply.obstacle_clearance_mm 1 and half a cell diagonal) and a margin. Nearer, the
// placement would be infeasible by construction (a start or learned end inside an obstacle refuses).
constexpr double kEndClearanceMm = 6.0;

Vec vec3Of(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

}  // namespace

std::vector<Eigen::Vector3d> learnedPath2d(const nlohmann::json& k) {
  const nlohmann::json& plane = k.at("plane");
  const Vec c = vec3Of(plane.at("centroid")), u = vec3Of(plane.at("u")), v = vec3Of(plane.at("v"));
  std::vector<Vec> out;
  for (const auto& p : k.at("path2d")) out.emplace_back(c + p.at(0).get<double>() * u + p.at(1).get<double>() * v);
  return out;
}

namespace {

std::vector<std::vector<Vec>> paths2d(const nlohmann::json& knowledge) {
  std::vector<std::vector<Vec>> out;
  for (const auto& [id, k] : knowledge.at("tasklets").items())
    if (k.value("type", "") == "2d") out.push_back(learnedPath2d(k));
  return out;
}

// The learned start and end of every tasklet that has them (linear, force, sync), task frame.
std::vector<Vec> taskletEnds(const nlohmann::json& knowledge) {
  std::vector<Vec> out;
  for (const auto& [id, k] : knowledge.at("tasklets").items())
    for (const char* key : {"start", "end"})
      if (k.contains(key) && k.at(key).contains("p")) out.push_back(vec3Of(k.at(key).at("p")));
  return out;
}

// Every point the knowledge places in the task frame: tasklet ends, 2d paths.
std::vector<Vec> learnedPoints(const nlohmann::json& knowledge) {
  std::vector<Vec> out = taskletEnds(knowledge);
  for (const auto& path : paths2d(knowledge)) out.insert(out.end(), path.begin(), path.end());
  return out;
}

Vec middleOf(const std::vector<Vec>& points) {
  if (points.empty()) return Vec::Zero();
  Vec lo = points.front(), hi = points.front();
  for (const Vec& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return 0.5 * (lo + hi);
}

// Jaws (x_V) along the port-to-tip line, y_V towards basis up.
Quat alongPort(const Vec& port, const Vec& tip) {
  const Vec x = (tip - port).normalized();
  Vec y = Vec::UnitY() - Vec::UnitY().dot(x) * x;
  y = y.norm() > 1e-9 ? y.normalized() : x.unitOrthogonal();
  Eigen::Matrix3d r;
  r << x, y, x.cross(y);
  return Quat(r);
}

Eigen::Isometry3d poseOf(const Vec& p, const Quat& q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = q.normalized().toRotationMatrix();
  t.translation() = p;
  return t;
}

void need(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

model::SceneObstacle sphereAt(const Vec& c) {
  model::SceneObstacle o;
  o.type = model::SceneObstacle::Type::Sphere;
  o.center_mm = c;
  o.radius_mm = 2.0;
  return o;
}

model::SceneObstacle cubeAt(const Vec& c) {
  model::SceneObstacle o;
  o.type = model::SceneObstacle::Type::Box;
  o.center_mm = c;
  o.half_mm = Vec::Constant(1.5);
  return o;
}

nlohmann::ordered_json obstacleJson(const model::SceneObstacle& o) {
  const Vec& c = o.center_mm;
  nlohmann::ordered_json j;
  j["type"] = o.type == model::SceneObstacle::Type::Sphere ? "sphere" : "box";
  j["center"] = {c.x(), c.y(), c.z()};
  if (o.type == model::SceneObstacle::Type::Sphere) {
    j["radius"] = o.radius_mm;
    return j;
  }
  const Quat& q = o.orientation;
  j["half"] = {o.half_mm.x(), o.half_mm.y(), o.half_mm.z()};
  j["q"] = {q.w(), q.x(), q.y(), q.z()};
  return j;
}

// Whether the set-up's arms reach every track's first recorded pose (the demonstration was made on it); a
// programmed track's with its jaws along the port, as it is placed.
bool recordedStartsReachable(const Task& task, const io::Recording& demo, const model::SetUp& setup) {
  for (const auto& [id, samples] : demo.tracks) {
    const model::Track* track = nullptr;
    for (const model::Track& t : setup.tracks)
      if (t.id == id) track = &t;
    if (!track || samples.empty()) return false;
    const TrackDef* def = task.track(id);
    const Vec p = samples.front().position;
    const Quat q = def && def->learned ? samples.front().orientation : alongPort(track->port_mm, p);
    if (!track->kinematics().solve(poseOf(p, q), {track->home, {}}).ok) return false;
  }
  return true;
}

}  // namespace

TaskStart taskStartOf(const Task& task, const io::Recording& demo, const nlohmann::json& knowledge,
                      const model::SetUp& setup) {
  const PrepareResult prepared = prepare(task, demo);
  need(prepared.reason.empty(), "the demonstration does not prepare: " + prepared.reason);
  const Prepared& pr = prepared.prepared;
  const Eigen::Isometry3d task_T_basis = pr.basis_T_task.inverse();
  TaskStart out;
  for (const auto& [id, samples] : demo.tracks) {
    need(!samples.empty(), "the demonstration's track " + std::to_string(id) + " has no sample");
    const TrackDef* def = task.track(id);
    const auto span = pr.spans.find(id);
    Eigen::Isometry3d basis_T_tip = poseOf(samples.front().position, samples.front().orientation);
    if (def && def->learned && span != pr.spans.end()) {
      const Signal& s = pr.signals.at(id);
      basis_T_tip = poseOf(s.positionAt(span->second.t0), s.q[s.index(span->second.t0)]);
    } else {
      setup.track(id);                     // a track the set-up lacks: ConfigError naming it
      basis_T_tip.linear().setIdentity();  // oriented along the port once placed (sceneAt)
    }
    out.task_T_tip[id] = task_T_basis * basis_T_tip;
    out.grip_closed[id] = samples.front().grip > 0.5;
    if (!(def && def->learned)) out.along_port.push_back(id);
  }
  out.centre = middleOf(learnedPoints(knowledge));
  out.recorded_basis_T_task = pr.basis_T_task;
  out.recorded_reachable = recordedStartsReachable(task, demo, setup);
  return out;
}

Eigen::Isometry3d situsPlacement(const model::SetUp& setup, const Eigen::Vector3d& task_centre) {
  Eigen::Isometry3d out = taskFrame(Vec::Zero(), setup.situs_task_x);
  out.translation() = setup.situs_center_mm - out.linear() * task_centre;
  return out;
}

model::Scene sceneAt(const TaskStart& start, const model::SetUp& setup, const Eigen::Isometry3d& basis_T_task) {
  model::Scene scene;
  scene.setup = setup;
  scene.thread_end_mm = setup.situs_center_mm;
  for (const auto& [id, task_T_tip] : start.task_T_tip) {
    model::SceneTrackState t;
    t.id = id;
    t.basis_T_tip = basis_T_task * task_T_tip;
    if (std::find(start.along_port.begin(), start.along_port.end(), id) != start.along_port.end())
      t.basis_T_tip.linear() = alongPort(setup.track(id).port_mm, t.basis_T_tip.translation()).toRotationMatrix();
    t.grip_closed = start.grip_closed.at(id);
    scene.tracks[id] = t;
  }
  if (scene.tracks.count(3)) scene.thread_end_mm = scene.tracks.at(3).basis_T_tip.translation();
  return scene;
}

PlacementDrawer::PlacementDrawer(const nlohmann::json& knowledge, TaskStart start, model::SetUp setup,
                                 PlacementOptions options, std::uint64_t seed)
    : knowledge_(knowledge), start_(std::move(start)), setup_(std::move(setup)), options_(options), rng_(seed) {
  need(std::isfinite(options_.tilt_max_deg) && options_.tilt_max_deg >= 0.0 && options_.tilt_max_deg <= 90.0,
       "tilt must lie in 0..90 deg");
  need(std::isfinite(options_.shift_max_mm) && options_.shift_max_mm >= 0.0 && options_.shift_max_mm <= 200.0,
       "shift must lie in 0..200 mm");
  need(options_.max_draws >= 1 && options_.max_draws <= 10000, "max_draws must lie in 1..10000");
  need(knowledge_.contains("tasklets") && knowledge_.at("tasklets").is_object(), "the knowledge has no tasklets");
}

namespace {

Vec unitVector(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const Vec v(n(rng), n(rng), n(rng));
    if (v.norm() > 1e-6) return v.normalized();
  }
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace

Placement PlacementDrawer::next() {
  Placement p;
  p.index = index_++;
  const Eigen::Isometry3d from = base(p.from_demonstration);
  const Vec pivot = from * start_.centre;
  for (p.draws = 1; p.draws <= options_.max_draws; ++p.draws) {
    p.tilt_axis = unitVector(rng_);
    p.tilt_deg = uniform(rng_, 0.0, options_.tilt_max_deg);
    p.shift_mm = unitVector(rng_) * uniform(rng_, 0.0, options_.shift_max_mm);
    Eigen::Isometry3d move = Eigen::Isometry3d::Identity();
    move.translate(pivot + p.shift_mm);
    move.rotate(Eigen::AngleAxisd(kinematics::deg2rad(p.tilt_deg), p.tilt_axis));
    move.translate(-pivot);
    // The frame apply rebuilds from the moved tips (its y follows basis up again): the scene is the start in it.
    const Eigen::Isometry3d moved = move * from;
    p.basis_T_task = taskFrame(moved.translation(), moved * Vec::UnitX());
    p.scene = sceneAt(start_, setup_, p.basis_T_task);
    if (!reachable(p.scene)) continue;
    p.scene.file = "placement " + std::to_string(p.index);
    addObstacle(p);
    return p;
  }
  throw std::runtime_error("placement " + std::to_string(p.index) + ": no reachable start in " +
                           std::to_string(options_.max_draws) + " draws");
}

Eigen::Isometry3d PlacementDrawer::base(bool& from_demonstration) const {
  from_demonstration = options_.base == PlacementBase::kDemonstration ||
                       (options_.base == PlacementBase::kAuto && start_.recorded_reachable);
  return from_demonstration ? start_.recorded_basis_T_task : situsPlacement(setup_, start_.centre);
}

bool PlacementDrawer::reachable(const model::Scene& scene) const {
  for (const auto& [id, t] : scene.tracks) {
    const model::Track& track = setup_.track(id);
    if (!track.kinematics().solve(t.basis_T_tip, {track.home, {}}).ok) return false;
  }
  return true;
}

void PlacementDrawer::addObstacle(Placement& p) {
  const bool wanted = options_.obstacles == PlacementObstacles::kAll ||
                      (options_.obstacles == PlacementObstacles::kAlternate && p.index % 2 == 1);
  const std::vector<std::vector<Vec>> paths = paths2d(knowledge_);
  if (!wanted || paths.empty()) return;
  std::vector<Vec> ends = taskletEnds(knowledge_);
  for (const auto& path : paths) ends.insert(ends.end(), {path.front(), path.back()});
  auto clearOfEnds = [&](const Vec& c) {
    return std::all_of(ends.begin(), ends.end(), [&](const Vec& e) { return (c - e).norm() >= kEndClearanceMm; });
  };
  const std::vector<Vec>& path = paths[static_cast<std::size_t>(p.index / 2) % paths.size()];
  for (int tries = 0; tries < 1000; ++tries) {
    const auto at = static_cast<std::size_t>(uniform(rng_, 0.3, 0.6) * static_cast<double>(path.size()));
    const Vec c = path[std::min(at, path.size() - 1)];
    if (!clearOfEnds(c)) continue;
    const Vec basis_c = p.basis_T_task * c;
    p.scene.obstacles.push_back((p.index / 2) % 3 == 0 ? cubeAt(basis_c) : sphereAt(basis_c));
    return;
  }
}

nlohmann::ordered_json sceneJson(const model::Scene& scene) {
  nlohmann::ordered_json j;
  j["schema"] = "aramis.scene/1";
  for (const auto& [id, t] : scene.tracks) {
    const Vec p = t.basis_T_tip.translation();
    const Quat q(t.basis_T_tip.linear());
    j["tracks"][std::to_string(id)] = {{"pose", {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()}},
                                       {"grip", t.grip_closed ? 1 : 0}};
  }
  const Vec& e = scene.thread_end_mm;
  j["thread_end"] = {e.x(), e.y(), e.z()};
  j["obstacles"] = nlohmann::ordered_json::array();
  for (const model::SceneObstacle& o : scene.obstacles) j["obstacles"].push_back(obstacleJson(o));
  return j;
}

}  // namespace aramis::skill
