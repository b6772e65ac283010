// skill::Instantiator (thesis 5.7.4-5.7.6): task frame, per-tasklet instantiation in dependency order,
// scheduling, sampling, checking. The per-type parts live in instantiation_<type>.cpp.
#include "aramis/skill/instantiation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include "aramis/model/config_error.hpp"
#include "aramis/model/json_reader.hpp"
#include "aramis/skill/events.hpp"
#include "aramis/trajectory/planning_config.hpp"
#include "instantiation_detail.hpp"

namespace aramis::skill {

namespace inst {

Piece::Piece(std::vector<Waypoint> pts) : pts_(std::move(pts)) {}

Waypoint Piece::at(double t) const {
  if (pts_.empty()) return {};
  if (t <= pts_.front().t) return pts_.front();
  if (t >= pts_.back().t) return pts_.back();
  const auto it = std::upper_bound(pts_.begin(), pts_.end(), t, [](double v, const Waypoint& w) { return v < w.t; });
  const Waypoint& b = *it;
  const Waypoint& a = *(it - 1);
  const double span = b.t - a.t;
  const double s = span > 0.0 ? (t - a.t) / span : 1.0;
  Waypoint w;
  w.t = t;
  w.p = a.p + s * (b.p - a.p);
  w.q = a.q.slerp(s, b.q).normalized();
  w.grip = a.grip;
  w.f = a.f + s * (b.f - a.f);
  return w;
}

void Piece::scaleTime(double factor) {
  for (Waypoint& w : pts_) w.t *= factor;
}

TrackState endState(const Piece& piece) { return {piece.back().p, piece.back().q, piece.back().grip}; }

const nlohmann::json& Context::learned(const TaskletDef& def) const {
  const std::string id = def.id.str();
  if (!knowledge.contains("tasklets") || !knowledge.at("tasklets").contains(id))
    throw Refusal(describe(task, def.id) + ": the knowledge base has nothing learned for it");
  return knowledge.at("tasklets").at(id);
}

Quat Context::toBasis(const Quat& task_q) const {
  return Quat(basis_T_task.linear() * task_q.toRotationMatrix()).normalized();
}

std::string describe(const Task& task, const TaskletRef& id) {
  std::string s = "track " + std::to_string(id.track);
  if (const TrackDef* t = task.track(id.track); t && !t->name.empty()) s += " (" + t->name + ")";
  s += ", tasklet " + id.str();
  if (const TaskletDef* d = task.tasklet(id)) s += std::string(" (") + toString(d->type) + ")";
  return s;
}

Vec vecOf(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

Quat quatOf(const nlohmann::json& j) {
  return Quat(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>(), j.at(3).get<double>()).normalized();
}

void appendAfter(std::vector<Waypoint>& pts, const Piece& next) {
  const double t0 = pts.empty() ? 0.0 : pts.back().t;
  for (std::size_t i = pts.empty() ? 0 : 1; i < next.points().size(); ++i) {
    Waypoint w = next.points()[i];
    w.t += t0;
    pts.push_back(w);
  }
}

Piece straightMove(const TrackState& from, const Vec& to_p, const Quat& to_q, double duration, double step_s) {
  const int n = std::max(2, static_cast<int>(std::ceil(duration / step_s)) + 1);
  Quat target = to_q;
  if (target.dot(from.q) < 0.0) target.coeffs() *= -1.0;
  std::vector<Waypoint> pts;
  pts.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / (n - 1);
    const double s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));  // minimum jerk
    Waypoint w;
    w.t = u * duration;
    w.p = from.p + s * (to_p - from.p);
    w.q = from.q.slerp(s, target).normalized();
    w.grip = from.grip;
    pts.push_back(w);
  }
  return Piece(std::move(pts));
}

Piece linkMove(const Context& c, const TrackState& from, const Vec& to_p, const Quat& to_q) {
  const double gap = (to_p - from.p).norm();
  if (gap < c.settings.link_tolerance_mm && from.q.angularDistance(to_q) < 1e-3) return {};
  const double duration = std::max(0.1, 1.875 * gap / c.settings.link_speed_mm_s);  // peak speed = link speed
  return straightMove(from, to_p, to_q, duration);
}

void applyEndGrip(const TaskletDef& def, Piece& piece) {
  if (def.end != EventType::kGripClose && def.end != EventType::kGripOpen) return;
  std::vector<Waypoint> pts = piece.points();
  Waypoint last = pts.back();
  last.grip = def.end == EventType::kGripClose ? 1.0 : 0.0;
  last.f = Vec::Zero();
  pts.push_back(last);  // same time: the change happens at the end
  piece = Piece(std::move(pts));
}

model::Scene sceneWithStartPostures(const Context& c) {
  model::Scene scene = c.scene;
  for (model::Track& t : scene.setup.tracks)
    if (const auto it = c.start_joints.find(t.id); it != c.start_joints.end()) t.home = it->second.robot;
  return scene;
}

std::vector<kinematics::ArmJoints> startPostures(const model::Track& track, const kinematics::Transform& basis_T_tip) {
  const kinematics::ArmKinematics arm = track.kinematics();
  const kinematics::ArmSolution nearest = arm.solve(basis_T_tip, {track.home, {}});
  if (!nearest.ok) return {};
  std::vector<kinematics::ArmJoints> out{nearest.joints};
  kinematics::IkSolutions all;
  arm.robotIk().solveAll(arm.mounting().basisTRobot().inverse() * nearest.basis_T_flange, all);
  const kinematics::Branch b = arm.robotIk().classify(nearest.joints.robot);
  std::vector<kinematics::Joints> others;
  for (const kinematics::IkSolution& s : all)
    if (s.branch.shoulder_back == b.shoulder_back && s.branch.elbow_down == b.elbow_down &&
        (s.q - nearest.joints.robot).norm() > 1e-6)
      others.push_back(s.q);
  std::sort(others.begin(), others.end(), [&](const kinematics::Joints& x, const kinematics::Joints& y) {
    return (x - track.home).norm() < (y - track.home).norm();
  });
  for (const kinematics::Joints& q : others) out.push_back({q, nearest.joints.instrument});
  return out;
}

std::vector<kinematics::ArmJoints> startPosturesAllBranches(const model::Track& track,
                                                            const kinematics::Transform& basis_T_tip) {
  std::vector<kinematics::ArmJoints> out = startPostures(track, basis_T_tip);
  if (out.empty()) return out;
  const kinematics::ArmKinematics arm = track.kinematics();
  const kinematics::ArmSolution nearest = arm.solve(basis_T_tip, {track.home, {}});
  kinematics::IkSolutions all;
  arm.robotIk().solveAll(arm.mounting().basisTRobot().inverse() * nearest.basis_T_flange, all);
  const kinematics::Branch b = arm.robotIk().classify(nearest.joints.robot);
  // Per other shoulder/elbow branch, its solutions nearest home first; the branches in the order of their best.
  std::vector<std::vector<kinematics::Joints>> branches;
  for (const kinematics::IkSolution& s : all) {
    if (s.branch.shoulder_back == b.shoulder_back && s.branch.elbow_down == b.elbow_down) continue;
    const auto same = [&](const std::vector<kinematics::Joints>& list) {
      const kinematics::Branch o = arm.robotIk().classify(list.front());
      return o.shoulder_back == s.branch.shoulder_back && o.elbow_down == s.branch.elbow_down;
    };
    const auto it = std::find_if(branches.begin(), branches.end(), same);
    if (it == branches.end())
      branches.push_back({s.q});
    else
      it->push_back(s.q);
  }
  const auto home_distance = [&](const kinematics::Joints& q) { return (q - track.home).norm(); };
  for (auto& list : branches)
    std::sort(list.begin(), list.end(), [&](const kinematics::Joints& x, const kinematics::Joints& y) {
      return home_distance(x) < home_distance(y);
    });
  std::sort(branches.begin(), branches.end(),
            [&](const auto& x, const auto& y) { return home_distance(x.front()) < home_distance(y.front()); });
  for (const auto& list : branches)
    for (const kinematics::Joints& q : list) out.push_back({q, nearest.joints.instrument});
  return out;
}

namespace {

TaskletInstance instantiateOne(Context& c, const TrackDef& track, const TaskletDef& def, const TrackState& current) {
  if (!track.learned) return instantiateProgrammed(c, def, current);
  switch (def.type) {
    case TaskletType::kLinear: return instantiateLinear(c, def, current);
    case TaskletType::kForce: return instantiateForce(c, def, current);
    case TaskletType::kSync: return instantiateSync(c, def, current);
    case TaskletType::k2d: return instantiate2d(c, def, current);
    case TaskletType::kRelease: return instantiateProgrammed(c, def, current);
  }
  return {};
}

// Instantiates every tasklet: track by track, each tasklet once its geometric dependencies are done.
void instantiateAll(Context& c) {
  std::map<int, std::size_t> next;
  std::map<int, TrackState> state = c.initial;
  std::size_t remaining = 0;
  for (const TrackDef& t : c.task.tracks) remaining += t.tasklets.size();
  while (remaining > 0) {
    bool progress = false;
    for (const TrackDef& t : c.task.tracks) {
      std::size_t& k = next[t.id];
      while (k < t.tasklets.size()) {
        const TaskletDef& def = t.tasklets[k];
        const auto deps = geometryDependencies(c, def);
        if (!std::all_of(deps.begin(), deps.end(), [&](const TaskletRef& r) { return c.done.count(r.str()) > 0; }))
          break;
        TaskletInstance inst = instantiateOne(c, t, def, state[t.id]);
        inst.def = &def;
        state[t.id] = endState(inst.main.empty() ? inst.lead_in : inst.main);
        c.done[def.id.str()] = std::move(inst);
        ++k;
        --remaining;
        progress = true;
      }
    }
    if (!progress)
      throw Refusal("the tasklets' geometric dependencies form a cycle (sync partner or programmed target)");
  }
}

std::vector<InstantiatedPrimitive> primitiveList(const Task& task, const std::map<std::string, TaskletInstance>& all) {
  std::vector<InstantiatedPrimitive> out;
  for (const TrackDef& t : task.tracks)
    for (const TaskletDef& d : t.tasklets) {
      const TaskletInstance& i = all.at(d.id.str());
      out.push_back({d.id, d.type, i.start, i.end()});
    }
  return out;
}

}  // namespace

// The first tasklet of a track that a hold-back of its sync tasklet k changes: the learned linear tasklet before it
// (whose end is held back with it, heldBackBeforeSync), else k itself.
std::size_t firstHeldBack(const TrackDef& track, std::size_t k) {
  return k > 0 && track.tasklets[k - 1].type == TaskletType::kLinear ? k - 1 : k;
}

// Instantiates the track's tasklets from index `from` on again, from where the tasklet before it ends.
void reinstantiateFrom(Context& c, const TrackDef& track, std::size_t from) {
  TrackState state = c.initial.at(track.id);
  if (from > 0) {
    const TaskletInstance& prev = c.done.at(track.tasklets[from - 1].id.str());
    state = endState(prev.main.empty() ? prev.lead_in : prev.main);
  }
  for (std::size_t j = from; j < track.tasklets.size(); ++j) {
    const TaskletDef& d = track.tasklets[j];
    TaskletInstance inst = instantiateOne(c, track, d, state);
    inst.def = &d;
    state = endState(inst.main.empty() ? inst.lead_in : inst.main);
    c.done[d.id.str()] = std::move(inst);
  }
}

bool retractSyncAt(Context& c, const CollisionRefusal& e, const collision::SetUpCollisionModel& model) {
  const auto shaft = [&](const collision::PartRef& r) {
    const std::string n = r.scene() ? std::string() : model.partName(r);
    return model.instrumentPart(r) && n.size() >= 6 && n.compare(n.size() - 6, 6, ".shaft") == 0;
  };
  if (c.settings.sync_retract_mm <= 0.0 || !shaft(e.pair().a) || !shaft(e.pair().b)) return false;
  for (const int id : {e.pair().a.track, e.pair().b.track}) {
    const TrackDef* track = c.task.track(id);
    if (!track || !track->learned) continue;
    for (std::size_t k = 0; k < track->tasklets.size(); ++k) {
      const TaskletDef& def = track->tasklets[k];
      if (def.type != TaskletType::kSync) continue;
      // From where the track waits for the sync tasklet (the end of the linear tasklet before it; else the start
      // of its link move) to the end of the tasklet after it, which starts where it ends.
      const TaskletInstance& i = c.done.at(def.id.str());
      const std::size_t first = firstHeldBack(*track, k);
      const double from = first < k ? c.done.at(track->tasklets[first].id.str()).end() : i.start - i.lead();
      const double until = k + 1 < track->tasklets.size() ? c.done.at(track->tasklets[k + 1].id.str()).end() : i.end();
      if (e.t() < from - 1e-9 || e.t() > until + 1e-9) continue;
      const bool later_2d = std::any_of(track->tasklets.begin() + static_cast<std::ptrdiff_t>(k), track->tasklets.end(),
                                        [](const TaskletDef& d) { return d.type == TaskletType::k2d; });
      double& retract = c.sync_retract_mm[def.id.str()];
      if (later_2d || retract + 2.0 > c.settings.sync_retract_mm + 1e-9) return false;
      retract += 2.0;
      reinstantiateFrom(c, *track, first);
      return true;
    }
  }
  return false;
}

// Whether a link move or a learned linear move of a task track of the pair runs at the collision's time.
bool inLinkMove(const Context& c, const CollisionRefusal& e) {
  for (const collision::PartRef& r : {e.pair().a, e.pair().b}) {
    const TrackDef* track = r.scene() ? nullptr : c.task.track(r.track);
    if (!track) continue;
    for (const TaskletDef& d : track->tasklets) {
      const TaskletInstance& i = c.done.at(d.id.str());
      if (!i.lead_in.empty() && e.t() >= i.start - i.lead() - 1e-9 && e.t() <= i.start + 1e-9) return true;
      const bool linear = track->learned && d.type == TaskletType::kLinear && !i.main.empty();
      if (linear && e.t() >= i.start - 1e-9 && e.t() <= i.end() + 1e-9) return true;
    }
  }
  return false;
}

std::string linkDetourFailure(const Context& c) {
  return " (no detour of its straight move via a point up to apply.link_detour_mm " +
         std::to_string(c.settings.link_detour_mm) + " mm off its middle keeps the parts " +
         std::to_string(c.settings.link_detour_clearance_mm) + " mm apart and free of other collisions)";
}

std::string syncRetractFailure(const Context& c) {
  std::string out;
  for (const auto& [id, mm] : c.sync_retract_mm)
    out += " (tasklet " + id + " held back " + std::to_string(mm) +
           " mm along its jaw axis, at most apply.sync_retract_mm)";
  return out;
}

// One instantiation with the context's start postures: tasklets, schedule, sampling, check (throws Refusal).
void attempt(Context& c, SkillResult& result) {
  using Clock = std::chrono::steady_clock;
  auto t = Clock::now();
  instantiateAll(c);
  result.timing_ms["instantiate"] += msSince(t);
  // A piece too fast for a joint is slowed down and the whole skill scheduled and checked again (the other
  // tracks' waits follow from the new timing); the refusal stays when the slow-down would exceed its bound.
  std::map<std::string, double> stretch;
  std::map<std::string, int> detours;
  for (;;) {
    t = Clock::now();
    schedule(c.task, c.done);
    result.primitives = primitiveList(c.task, c.done);
    result.timing_ms["schedule"] += msSince(t);
    t = Clock::now();
    result.recording = sampleTracks(c.task, c.initial, c.done, sampleCycle(c.settings, c.scene.setup, c.task));
    result.timing_ms["sample"] += msSince(t);
    t = Clock::now();
    try {
      checkSkill(c, result.recording, result.primitives);
      result.timing_ms["check"] += msSince(t);
      return;
    } catch (const CollisionRefusal& e) {
      // A link or linear move that collides is led round the collision, or a sync tasklet whose shaft meets its
      // partner's is held back along its jaw axis; then the skill is scheduled and checked again.
      result.timing_ms["check"] += msSince(t);
      if (detourLinkAt(c, e, detours)) continue;
      if (retractSyncAt(c, e, collision::SetUpCollisionModel(c.scene.setup))) continue;
      throw Refusal(
          std::string(e.what()) + (inLinkMove(c, e) ? linkDetourFailure(c) : std::string()) + syncRetractFailure(c),
          e.postureTrack());
    } catch (const JointSpeedRefusal& e) {
      result.timing_ms["check"] += msSince(t);
      if (!slowDownAt(c, e, stretch))
        throw Refusal(std::string(e.what()) + " (slowing the motion there down by " + std::to_string(e.ratio()) +
                          " more would exceed apply.max_slowdown " + std::to_string(c.settings.max_slowdown) +
                          ", or no motion of the track runs there)",
                      e.postureTrack());
    }
  }
}

}  // namespace inst

int workerThreads(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

VobsBackend cpuVobsBackend(int threads) {
  // One pool for every map of the back end (its threads started once); maps are computed one at a time.
  struct Shared {
    std::mutex mutex;
    fluid::CpuVobs vobs;
    explicit Shared(int n) : vobs(n) {}
  };
  auto shared = std::make_shared<Shared>(workerThreads(threads));
  return [shared](const fluid::VirtualObstacleProblem& p) {
    const std::lock_guard<std::mutex> lock(shared->mutex);
    return shared->vobs.compute(p);
  };
}

namespace {

InstantiationSettings withWorkers(InstantiationSettings s) {
  s.threads = workerThreads(s.threads);
  return s;
}

}  // namespace

Instantiator::Instantiator(const Task& task, InstantiationSettings settings, VobsBackend vobs)
    : task_(task),
      settings_(withWorkers(std::move(settings))),
      vobs_(vobs ? std::move(vobs) : cpuVobsBackend(settings_.threads)) {}

double sampleCycle(const InstantiationSettings& s, const model::SetUp& setup, const Task& task) {
  if (s.cycle_s > 0.0) return s.cycle_s;
  double cycle = 0.0071;
  for (const TrackDef& t : task.tracks) cycle = std::min(cycle, setup.track(t.id).robot.controller_cycle_s);
  return cycle;
}

SkillResult Instantiator::apply(const nlohmann::json& knowledge, const model::Scene& scene) const {
  using Clock = std::chrono::steady_clock;
  const auto t_total = Clock::now();
  SkillResult result;
  inst::Context c(task_, settings_, knowledge, scene, vobs_);
  c.fluids = &result.fluids;
  c.timing = &result.timing_ms;
  std::map<std::string, fluid::StirredRun> fluid_runs;
  c.fluid_runs = &fluid_runs;
  c.tip_speed_max_mm_s = trajectory::PlanningConfig::loadNamed(settings_.planning).tip_speed_max_mm_s;
  for (const TrackDef& t : task_.tracks) {
    const model::SceneTrackState& s = scene.track(t.id);  // ConfigError naming the scene file when missing
    c.initial[t.id] = {s.basis_T_tip.translation(), inst::Quat(s.basis_T_tip.linear()).normalized(),
                       s.grip_closed ? 1.0 : 0.0};
  }
  // The task frame of learning (events.hpp taskFrame) from the first two learned tracks' initial tips.
  std::vector<int> learned;
  for (const TrackDef& t : task_.tracks)
    if (t.learned) learned.push_back(t.id);
  if (!learned.empty()) {
    const inst::Vec a = c.initial[learned[0]].p;
    const inst::Vec b = learned.size() > 1 ? c.initial[learned[1]].p : a + inst::Vec::UnitX();
    c.basis_T_task = taskFrame(a, b);
  }
  result.basis_T_task = c.basis_T_task;
  result.timing_ms["vobs"] = 0.0;
  result.timing_ms["fluid"] = 0.0;
  // Start postures per track (the scene gives tip poses, not joints): the one nearest home first; a refusal that
  // names a track's posture (a joint limit or speed along its motion, its fluid blocked) is retried from that
  // track's next posture, so that a wrist on the wrong side of its singularity does not refuse a feasible scene.
  std::map<int, std::vector<kinematics::ArmJoints>> postures;
  std::map<int, std::size_t> choice;
  for (const TrackDef& t : task_.tracks)
    postures[t.id] = inst::startPosturesAllBranches(scene.setup.track(t.id), scene.track(t.id).basis_T_tip);
  std::string first_reason;
  int tried = 0;
  for (;;) {
    ++tried;
    c.done.clear();
    c.sync_retract_mm.clear();
    result.fluids.clear();
    c.start_joints.clear();
    for (const auto& [id, list] : postures)
      if (!list.empty()) c.start_joints[id] = list[std::min(choice[id], list.size() - 1)];
    try {
      inst::attempt(c, result);
      break;
    } catch (const inst::Refusal& e) {
      if (first_reason.empty()) first_reason = e.what();
      const int k = e.postureTrack();
      if (k > 0 && choice[k] + 1 < postures[k].size() && tried < settings_.max_postures_tried) {
        ++choice[k];
        continue;
      }
      result.ok = false;
      result.reason = first_reason;
      if (tried > 1)
        result.reason +=
            " (refused from " + std::to_string(tried) + " combinations of start postures; last: " + e.what() + ")";
      result.recording = {};
      result.primitives.clear();
      result.timing_ms["total"] = inst::msSince(t_total);
      return result;
    }
  }
  result.ok = true;
  for (const auto& [id, samples] : result.recording.tracks)
    if (!samples.empty()) result.duration = std::max(result.duration, samples.back().t);
  result.timing_ms["total"] = inst::msSince(t_total);
  return result;
}

nlohmann::ordered_json resultJson(const SkillResult& r) {
  nlohmann::ordered_json out;
  out["ok"] = r.ok;
  if (!r.ok) {
    out["reason"] = r.reason;
    return out;
  }
  out["duration"] = r.duration;
  nlohmann::ordered_json prims = nlohmann::ordered_json::array();
  for (const InstantiatedPrimitive& p : r.primitives) {
    nlohmann::ordered_json j;
    j["track"] = p.id.track;
    j["index"] = p.id.index;
    j["type"] = toString(p.type);
    j["t0"] = p.t0;
    j["t1"] = p.t1;
    prims.push_back(j);
  }
  out["primitives"] = prims;
  nlohmann::ordered_json timing;
  for (const auto& [k, v] : r.timing_ms) timing[k] = v;
  out["timing_ms"] = timing;
  return out;
}

}  // namespace aramis::skill
