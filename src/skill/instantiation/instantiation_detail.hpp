#pragma once
// Internals of skill::Instantiator (instantiation.hpp), shared by its source files: the motion of one track
// over a tasklet (Piece), the per-type instantiation functions, scheduling, sampling and the final check.
#include <Eigen/Geometry>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "aramis/collision/collision_model.hpp"
#include "aramis/fluid/stirred_flow.hpp"
#include "aramis/skill/instantiation.hpp"

namespace aramis::skill::inst {

using Vec = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

// A refusal: no safe instantiation; the message names track, tasklet and what failed. `posture_track` names the
// track whose robot posture failed (joint limit or speed, a blocked fluid), where another start posture of that
// track may succeed; 0 otherwise.
class Refusal : public std::runtime_error {
 public:
  explicit Refusal(const std::string& what, int posture_track = 0)
      : std::runtime_error(what), posture_track_(posture_track) {}
  int postureTrack() const { return posture_track_; }

 private:
  int posture_track_ = 0;
};

// A joint speed limit exceeded in a piece of a track: `ratio` is the worst speed over its limit (> 1) in that piece,
// `first_ratio` the one at the first sample interval that exceeded it, `t_mid` the middle of that interval. The
// instantiation slows the piece there down (slowDownAt) and refuses only when that would exceed apply.max_slowdown.
class JointSpeedRefusal : public Refusal {
 public:
  JointSpeedRefusal(const std::string& what, int track, double t_mid, double ratio, double first_ratio = 0.0)
      : Refusal(what, track),
        track_(track),
        t_mid_(t_mid),
        ratio_(ratio),
        first_ratio_(first_ratio > 0.0 ? first_ratio : ratio) {}
  int track() const { return track_; }
  double tMid() const { return t_mid_; }
  double ratio() const { return ratio_; }
  double firstRatio() const { return first_ratio_; }

 private:
  int track_ = 0;
  double t_mid_ = 0.0;
  double ratio_ = 1.0;
  double first_ratio_ = 1.0;
};

// A collision found by the final check at sample `index` (time t) between `pair`: with the joints of every track at
// every sample (`joints`, `times`), so that a link move there can be led round it (detourLinkAt).
class CollisionRefusal : public Refusal {
 public:
  CollisionRefusal(const std::string& what, int posture_track, collision::PartPair pair, std::size_t index,
                   std::vector<double> times, std::vector<collision::TrackJoints> joints)
      : Refusal(what, posture_track),
        pair_(pair),
        index_(index),
        times_(std::move(times)),
        joints_(std::move(joints)) {}
  const collision::PartPair& pair() const { return pair_; }
  double t() const { return times_.at(index_); }
  const std::vector<double>& times() const { return times_; }
  const std::vector<collision::TrackJoints>& joints() const { return joints_; }

 private:
  collision::PartPair pair_;
  std::size_t index_ = 0;
  std::vector<double> times_;
  std::vector<collision::TrackJoints> joints_;
};

struct Waypoint {
  double t = 0.0;  // local time of the piece, s
  Vec p = Vec::Zero();
  Quat q = Quat::Identity();
  double grip = 0.0;  // a step function: the value of the last waypoint at or before t
  Vec f = Vec::Zero();
};

// The motion of one track over local time [0, duration()]: positions and forces interpolated linearly,
// orientations by slerp, the grip held from waypoint to waypoint.
class Piece {
 public:
  Piece() = default;
  explicit Piece(std::vector<Waypoint> pts);
  bool empty() const { return pts_.empty(); }
  double duration() const { return pts_.empty() ? 0.0 : pts_.back().t; }
  Waypoint at(double t) const;
  const Waypoint& front() const { return pts_.front(); }
  const Waypoint& back() const { return pts_.back(); }
  const std::vector<Waypoint>& points() const { return pts_; }
  void scaleTime(double factor);

 private:
  std::vector<Waypoint> pts_;
};

// Pose and grip of a track between tasklets.
struct TrackState {
  Vec p = Vec::Zero();
  Quat q = Quat::Identity();
  double grip = 0.0;
};
TrackState endState(const Piece& piece);

struct TaskletInstance {
  const TaskletDef* def = nullptr;
  Piece lead_in;  // straight link move right before the tasklet (may be empty)
  Piece main;
  double start = 0.0;  // scheduled start of `main`; the lead-in runs in [start - lead, start]
  double end() const { return start + main.duration(); }
  double lead() const { return lead_in.duration(); }
};

// What the per-type functions read and write.
struct Context {
  Context(const Task& t, const InstantiationSettings& s, const nlohmann::json& k, const model::Scene& sc,
          const VobsBackend& v)
      : task(t), settings(s), knowledge(k), scene(sc), vobs(v) {}
  const Task& task;
  const InstantiationSettings& settings;
  const nlohmann::json& knowledge;  // aramis.knowledge/1
  const model::Scene& scene;
  const VobsBackend& vobs;
  Eigen::Isometry3d basis_T_task = Eigen::Isometry3d::Identity();
  double tip_speed_max_mm_s = 150.0;
  std::map<int, TrackState> initial;                  // scene state per track
  std::map<int, kinematics::ArmJoints> start_joints;  // the posture chosen at the scene pose, per track
  std::map<std::string, TaskletInstance> done;        // instantiated so far, by id
  std::map<std::string, double> sync_retract_mm;      // sync tasklets held back along their jaw axis (retractSyncAt)
  std::vector<FluidInstance>* fluids = nullptr;       // 2d primitives' grids
  std::map<std::string, double>* timing = nullptr;    // accumulated ms
  // The fluid runs of this apply by their inputs (fluidRunKey): a run is a function of the grid, the stirring path
  // and the detour clearances alone, and the start postures tried in turn often give the same grid again (the map
  // of both wrist branches, a grid whose scene obstacles block the way), so each is simulated once.
  std::map<std::string, fluid::StirredRun>* fluid_runs = nullptr;

  const nlohmann::json& learned(const TaskletDef& def) const;  // Refusal when missing
  Vec toBasis(const Vec& task_p) const { return basis_T_task * task_p; }
  Vec dirToBasis(const Vec& task_d) const { return basis_T_task.linear() * task_d; }
  Quat toBasis(const Quat& task_q) const;
};

// The scene with every track's set-up home replaced by its chosen start posture: the virtual-obstacle problem
// takes each arm's branch from the IK solution nearest home at the scene pose.
model::Scene sceneWithStartPostures(const Context& c);

// The robot postures at a track's scene pose that a skill may start from: the solution nearest the set-up's home
// first, then the other in-limit solutions of the same shoulder and elbow branch (wrist flipped, joint turns of
// 2 pi), nearest home first. Empty when the pose is not reachable.
std::vector<kinematics::ArmJoints> startPostures(const model::Track& track, const kinematics::Transform& basis_T_tip);
// The start postures a skill is tried from: startPostures, then the in-limit solutions of the other shoulder and
// elbow branches (branch by branch, the branch whose best solution lies nearest home first; within a branch
// nearest home first). Near the wrist singularity of one elbow branch the other may hold the wrist far from it
// (scene 2 of the acceptance run: J5 -5 deg elbow down, -103 deg elbow up, docs/skill.md "Status").
std::vector<kinematics::ArmJoints> startPosturesAllBranches(const model::Track& track,
                                                            const kinematics::Transform& basis_T_tip);

// "track 2 (left), tasklet 2.3 (linear)"
std::string describe(const Task& task, const TaskletRef& id);

// Helpers over knowledge JSON.
Vec vecOf(const nlohmann::json& j);
Quat quatOf(const nlohmann::json& j);  // [w, x, y, z]

// A minimum-jerk straight move (rest to rest) with slerped orientation, sampled every `step_s`.
Piece straightMove(const TrackState& from, const Vec& to_p, const Quat& to_q, double duration, double step_s = 0.005);
// Appends `next` (its own time from 0, its first waypoint where `pts` ends) after the last waypoint of `pts`.
void appendAfter(std::vector<Waypoint>& pts, const Piece& next);
// A link move at the settings' link speed (empty when the gap is below the link tolerance).
Piece linkMove(const Context& c, const TrackState& from, const Vec& to_p, const Quat& to_q);
// Applies the tasklet's end event to the grip: grip_close closes, grip_open opens at the end of the piece.
void applyEndGrip(const TaskletDef& def, Piece& piece);

// Per tasklet type (instantiation_<type>.cpp). `current` is the track's state where the tasklet begins.
TaskletInstance instantiateLinear(Context& c, const TaskletDef& def, const TrackState& current);
TaskletInstance instantiateForce(Context& c, const TaskletDef& def, const TrackState& current);
TaskletInstance instantiateSync(Context& c, const TaskletDef& def, const TrackState& current);
TaskletInstance instantiate2d(Context& c, const TaskletDef& def, const TrackState& current);
TaskletInstance instantiateProgrammed(Context& c, const TaskletDef& def, const TrackState& current);
// Where a learned linear tasklet leads to a sync tasklet that is held back along its jaw axis (retractSyncAt): the
// same hold-back for its end (the pose the track waits at for the sync), along x_V of its end orientation `q`.
Vec heldBackBeforeSync(const Context& c, const TaskletDef& def, const Quat& q);
// Tasklets whose geometry needs another tasklet first (sync partner, programmed target).
std::vector<TaskletRef> geometryDependencies(const Context& c, const TaskletDef& def);

// Start times from the track order and the relations (thesis 5.7.6); '=' partners get equal durations.
void schedule(const Task& task, std::map<std::string, TaskletInstance>& instances);

// Slows down the piece (a tasklet's main motion or its lead-in) of the refusal's track that runs at its time:
// that piece's time base stretched by the worst ratio * (1 + apply.slowdown_margin), its path kept; where that
// exceeds the bound, by the first ratio only (near the wrist singularity a jump of the nearest IK solution at the
// coarser timing can vanish once the motion is slower, so a further check decides). `stretch` accumulates
// the factor per piece ("1.2" main, "1.2/lead" lead-in). Returns false (nothing changed) when no piece runs
// there (a jump while holding) or the accumulated factor would exceed apply.max_slowdown. The caller schedules
// again: the waits of the other tracks follow from the new timing.
bool slowDownAt(Context& c, const JointSpeedRefusal& e, std::map<std::string, double>& stretch);

// The tracks sampled every cycle_s from 0 to the end of the last tasklet (rows of docs/formats/trajectory.md).
io::Recording sampleTracks(const Task& task, const std::map<int, TrackState>& initial,
                           const std::map<std::string, TaskletInstance>& instances, double cycle_s);

// IK, joint speeds, Cartesian tip speed, collisions and scene obstacles at every sample; throws Refusal.
void checkSkill(const Context& c, const io::Recording& recording, const std::vector<InstantiatedPrimitive>& primitives);

// Whether the settings allow this colliding pair: with apply.instrument_contacts, an instrument's wrist (the jaws)
// touching another instrument (the thread wound round a jaw, a hand-over); shaft against shaft never.
bool allowedContact(const Context& c, const collision::SetUpCollisionModel& model, const collision::PartPair& p);
// The part of that rule that needs no boxes: with apply.instrument_contacts, an instrument's wrist against another
// instrument. The virtual-obstacle maps leave these pairs out, as the final check allows them.
bool allowedWristContact(const InstantiationSettings& s, const collision::SetUpCollisionModel& model,
                         const collision::PartRef& a, const collision::PartRef& b);

// Leads the link move (a tasklet's lead-in) of a task track of the refusal's pair that runs at its time round the
// collision: two straight moves via a point off the middle of the link, in 8 directions normal to it and at
// distances up to apply.link_detour_mm, the shortest detour that, with the other tracks as they were at each time,
// keeps the colliding pair apply.link_detour_clearance_mm apart (or 0.9 of their distance at the link's start or
// end where that is less), collides with nothing else, stays reachable and
// enters no scene obstacle. `detours` counts the detours per lead-in; each one may be replaced at most 3 times.
// Returns false (nothing changed) when no link move runs there or no detour qualifies; the caller schedules again.
bool detourLinkAt(Context& c, const CollisionRefusal& e, std::map<std::string, int>& detours);

// Where the refusal is a shaft of a task track meeting another task track's shaft while one of them runs a sync
// tasklet (the left jaw following the winding of 1.3), waits for it at the end of the learned linear tasklet before
// it (2.1: the right tip reaching the jaw at the end of 1.2), or runs the tasklet after it: that sync tasklet, and
// the end of a learned linear tasklet before it, are held back by 2 mm more along the jaw axis x_V (at most
// apply.sync_retract_mm in all), which moves the shaft's end away from where the other shaft crosses while leaving
// every winding number around the jaw axis unchanged (the axis is moved along itself); those tasklets and the
// rest of the track are instantiated again. Returns false (nothing changed) otherwise.
bool retractSyncAt(Context& c, const CollisionRefusal& e, const collision::SetUpCollisionModel& model);

// Milliseconds since t0 (the timing_ms entries of the result).
inline double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace aramis::skill::inst
