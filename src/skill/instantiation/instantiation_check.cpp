// The check of the whole instantiated skill before it is offered (thesis 5.7.4, 3.4.4): at every sample of every
// track trocar and robot IK within the joint limits (continuous with the previous sample), the joint speed limits
// of the robot and instrument descriptions, the Cartesian tip speed limit of the planning settings, the scene
// obstacles no tip may enter, and the collision model of the whole set-up (tracks outside the task at their
// scene pose, or home). The tracks' IK and the samples' collision tests are spread over apply.threads workers; the
// refusal is the one a single thread finds first (the first track in id order, the earliest sample).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <optional>
#include <sstream>
#include <thread>

#include "aramis/collision/collision_model.hpp"
#include "instantiation_detail.hpp"

namespace aramis::skill::inst {

namespace {

// Which tasklet a time of a track belongs to, for the message.
std::string where(const Context& c, int track, double t, const std::vector<InstantiatedPrimitive>& prims) {
  const InstantiatedPrimitive* last = nullptr;
  for (const InstantiatedPrimitive& p : prims) {
    if (p.id.track != track) continue;
    if (t >= p.t0 - 1e-9 && t <= p.t1 + 1e-9) return describe(c.task, p.id);
    if (p.t1 < t) last = &p;
  }
  const std::string tr = "track " + std::to_string(track);
  if (!last) return tr + ", before its first tasklet";
  return tr + ", between " + last->id.str() + " and the next tasklet (waiting or link move)";
}

std::string at(double t) {
  std::ostringstream s;
  s << " at t=" << t << " s";
  return s.str();
}

void checkJointSpeeds(const model::Track& track, const kinematics::ArmJoints& a, const kinematics::ArmJoints& b,
                      double dt, const std::string& place, double t) {
  const int id = track.id;
  const double t_mid = t - 0.5 * dt;
  for (int j = 0; j < kinematics::kRobotDof; ++j) {
    const double v = std::abs(b.robot[j] - a.robot[j]) / dt;
    const double limit = track.robot.chain.limits(j).max_speed_rad_s;
    if (v > limit)
      throw JointSpeedRefusal(place + at(t) + ": joint " + track.robot.joint_names[j] + " too fast (" +
                                  std::to_string(kinematics::rad2deg(v)) + " deg/s, limit " +
                                  std::to_string(kinematics::rad2deg(limit)) + "): a posture change or singularity",
                              id, t_mid, v / limit);
  }
  if (!track.instrument.has_wrist) return;
  const kinematics::InstrumentGeometry& g = track.instrument.geometry;
  const double yaw = std::abs(b.instrument.yaw_rad - a.instrument.yaw_rad) / dt;
  const double pitch = std::abs(b.instrument.pitch_rad - a.instrument.pitch_rad) / dt;
  const double roll = std::abs(b.instrument.roll_rad - a.instrument.roll_rad) / dt;
  const double ratio =
      std::max({yaw / g.yaw.max_speed_rad_s, pitch / g.pitch.max_speed_rad_s, roll / g.roll.max_speed_rad_s});
  if (ratio > 1.0)
    throw JointSpeedRefusal(place + at(t) + ": instrument wrist joints too fast (yaw " +
                                std::to_string(kinematics::rad2deg(yaw)) + ", pitch " +
                                std::to_string(kinematics::rad2deg(pitch)) + ", roll " +
                                std::to_string(kinematics::rad2deg(roll)) + " deg/s)",
                            id, t_mid, ratio);
}

// IK of every sample of one track, with the speed and obstacle checks on the way.
std::vector<kinematics::ArmJoints> solveTrack(const Context& c, int id,
                                              const std::vector<io::TrajectorySample>& samples,
                                              const std::vector<InstantiatedPrimitive>& prims) {
  const model::Track& track = c.scene.setup.track(id);
  const kinematics::ArmKinematics arm = track.kinematics();
  std::vector<kinematics::ArmJoints> joints;
  joints.reserve(samples.size());
  const auto start = c.start_joints.find(id);
  kinematics::ArmJoints current = start != c.start_joints.end() ? start->second : kinematics::ArmJoints{track.home, {}};
  // A joint speed above its limit is thrown once the piece where it happened ends, with the worst ratio over
  // that piece, so that one slow-down of the piece (slowDownAt) can cover all of it.
  std::optional<JointSpeedRefusal> too_fast;
  std::string too_fast_place;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const io::TrajectorySample& s = samples[i];
    if (too_fast && where(c, id, s.t, prims) != too_fast_place) throw JointSpeedRefusal(*too_fast);
    kinematics::Transform pose = kinematics::Transform::Identity();
    pose.linear() = s.orientation.toRotationMatrix();
    pose.translation() = s.position;
    const kinematics::ArmSolution sol = arm.solve(pose, current);
    // Any other refusal in the piece comes after a joint speed refusal found before it.
    const auto refuse = [&](const Refusal& r) {
      if (too_fast) throw JointSpeedRefusal(*too_fast);
      throw Refusal(r);
    };
    if (!sol.ok) refuse(Refusal(where(c, id, s.t, prims) + at(s.t) + ": not reachable (" + sol.message + ")", id));
    for (std::size_t k = 0; k < c.scene.obstacles.size(); ++k)
      if (c.scene.obstacles[k].contains(s.position))
        refuse(Refusal(where(c, id, s.t, prims) + at(s.t) + ": the tip enters scene obstacle " + std::to_string(k)));
    if (i > 0) {
      const double dt = s.t - samples[i - 1].t;
      const double v = (s.position - samples[i - 1].position).norm() / dt;
      if (v > c.tip_speed_max_mm_s * (1.0 + 1e-9))
        refuse(Refusal(where(c, id, s.t, prims) + at(s.t) + ": tip speed " + std::to_string(v) +
                       " mm/s above the limit " + std::to_string(c.tip_speed_max_mm_s) + " mm/s"));
      try {
        checkJointSpeeds(track, joints.back(), sol.joints, dt, where(c, id, s.t, prims), s.t);
      } catch (const JointSpeedRefusal& e) {
        if (!too_fast) {
          too_fast = e;
          too_fast_place = where(c, id, s.t, prims);
        } else if (e.ratio() > too_fast->ratio()) {
          too_fast = JointSpeedRefusal(e.what(), id, too_fast->tMid(), e.ratio(), too_fast->firstRatio());
        }
      }
    }
    current = sol.joints;
    joints.push_back(sol.joints);
  }
  if (too_fast) throw JointSpeedRefusal(*too_fast);
  return joints;
}

bool endsWith(const std::string& n, const std::string& suffix) {
  return n.size() >= suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

bool allowedWristContact(const InstantiationSettings& s, const collision::SetUpCollisionModel& model,
                         const collision::PartRef& a, const collision::PartRef& b) {
  if (!s.instrument_contacts || !model.instrumentPart(a) || !model.instrumentPart(b)) return false;
  return endsWith(model.partName(a), ".wrist") || endsWith(model.partName(b), ".wrist");
}

bool allowedContact(const Context& c, const collision::SetUpCollisionModel& model, const collision::PartPair& p) {
  return allowedWristContact(c.settings, model, p.a, p.b);
}

namespace {

// Runs body(begin, end) over `threads` contiguous chunks of [0, n) on their own threads (the first on the
// caller's); an exception of a chunk is rethrown after all have ended, the lowest chunk's first.
void forChunks(int threads, std::size_t n, const std::function<void(std::size_t, std::size_t)>& body) {
  const std::size_t t =
      std::clamp<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), 1, std::max<std::size_t>(n, 1));
  std::vector<std::exception_ptr> errors(t);
  const auto run = [&](std::size_t k) {
    try {
      body(n * k / t, n * (k + 1) / t);
    } catch (...) {
      errors[k] = std::current_exception();
    }
  };
  std::vector<std::thread> workers;
  workers.reserve(t - 1);
  for (std::size_t k = 1; k < t; ++k) workers.emplace_back(run, k);
  run(0);
  for (std::thread& w : workers) w.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

// IK of every track (each on its own worker): the refusal is that of the first track in id order, as when they
// are solved one after the other.
std::map<int, std::vector<kinematics::ArmJoints>> solveTracks(const Context& c, const io::Recording& rec,
                                                              const std::vector<InstantiatedPrimitive>& prims) {
  std::vector<int> ids;
  for (const auto& entry : rec.tracks) ids.push_back(entry.first);
  std::vector<std::vector<kinematics::ArmJoints>> solved(ids.size());
  std::vector<std::exception_ptr> errors(ids.size());
  forChunks(c.settings.threads, ids.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      try {
        solved[k] = solveTrack(c, ids[k], rec.tracks.at(ids[k]), prims);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  std::map<int, std::vector<kinematics::ArmJoints>> joints;
  for (std::size_t k = 0; k < ids.size(); ++k) joints[ids[k]] = std::move(solved[k]);
  return joints;
}

collision::TrackJoints jointsAt(const collision::TrackJoints& fixed,
                                const std::map<int, std::vector<kinematics::ArmJoints>>& joints, std::size_t i) {
  collision::TrackJoints tj = fixed;
  for (const auto& [id, js] : joints) tj[static_cast<std::size_t>(id - 1)] = js[i];
  return tj;
}

// The first colliding pair the settings do not allow at sample i, if any.
std::optional<collision::PartPair> forbiddenContact(const Context& c, collision::SetUpCollisionModel& model,
                                                    const collision::TrackJoints& tj) {
  if (!model.collides(tj)) return std::nullopt;
  const collision::CollisionReport report = model.check(tj);
  const auto allowed = [&](const collision::PartPair& p) { return allowedContact(c, model, p); };
  const auto it = std::find_if_not(report.pairs.begin(), report.pairs.end(), allowed);
  if (it == report.pairs.end()) return std::nullopt;
  return *it;
}

// The first sample with a forbidden contact (n if none), the samples split over the workers (a model each).
std::size_t firstForbiddenContact(const Context& c, const collision::TrackJoints& fixed,
                                  const std::map<int, std::vector<kinematics::ArmJoints>>& joints, std::size_t n) {
  std::atomic<std::size_t> first{n};
  forChunks(c.settings.threads, n, [&](std::size_t b, std::size_t e) {
    collision::SetUpCollisionModel model(c.scene.setup);
    for (std::size_t i = b; i < e && i < first.load(std::memory_order_relaxed); ++i) {
      if (!forbiddenContact(c, model, jointsAt(fixed, joints, i))) continue;
      std::size_t seen = first.load(std::memory_order_relaxed);
      while (i < seen && !first.compare_exchange_weak(seen, i, std::memory_order_relaxed)) {
      }
      return;
    }
  });
  return first.load();
}

}  // namespace

void checkSkill(const Context& c, const io::Recording& rec, const std::vector<InstantiatedPrimitive>& prims) {
  collision::SetUpCollisionModel model(c.scene.setup);
  collision::TrackJoints fixed = model.homeJoints();
  for (const model::Track& t : c.scene.setup.tracks) {
    if (rec.tracks.count(t.id) || !c.scene.tracks.count(t.id)) continue;
    const kinematics::ArmSolution s = t.kinematics().solve(c.scene.track(t.id).basis_T_tip, {t.home, {}});
    if (!s.ok) throw Refusal("track " + std::to_string(t.id) + ": its scene pose is not reachable (" + s.message + ")");
    fixed[static_cast<std::size_t>(t.id - 1)] = s.joints;
  }
  const std::map<int, std::vector<kinematics::ArmJoints>> joints = solveTracks(c, rec, prims);
  const std::size_t n = rec.tracks.empty() ? 0 : rec.tracks.begin()->second.size();
  const std::size_t i = firstForbiddenContact(c, fixed, joints, n);
  if (i >= n) return;
  const collision::PartPair pair = *forbiddenContact(c, model, jointsAt(fixed, joints, i));
  const double t = rec.tracks.begin()->second[i].t;
  const int track = pair.a.scene() ? pair.b.track : pair.a.track;
  // A robot link of a task track in the pair depends on the track's posture: another start posture may miss it.
  int posture_track = 0;
  for (const collision::PartRef& r : {pair.a, pair.b})
    if (!r.scene() && !model.instrumentPart(r) && joints.count(r.track) && !posture_track) posture_track = r.track;
  std::vector<double> times;
  std::vector<collision::TrackJoints> all;
  times.reserve(n);
  all.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    times.push_back(rec.tracks.begin()->second[k].t);
    all.push_back(jointsAt(fixed, joints, k));
  }
  throw CollisionRefusal(
      where(c, track, t, prims) + at(t) + ": collision " + model.partName(pair.a) + " / " + model.partName(pair.b),
      posture_track, pair, i, std::move(times), std::move(all));
}

}  // namespace aramis::skill::inst
