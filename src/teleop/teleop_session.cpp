#include "aramis/teleop/teleop_session.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aramis::teleop {

namespace {

// Smooth start and stop: 0 -> 1 with zero slope at both ends.
double smoothProgress(double u) {
  const double c = std::clamp(u, 0.0, 1.0);
  return 0.5 - 0.5 * std::cos(kinematics::kPi * c);
}

kinematics::Transform interpolate(const kinematics::Transform& a, const kinematics::Transform& b, double s) {
  kinematics::Transform out = kinematics::Transform::Identity();
  out.translation() = (1.0 - s) * a.translation() + s * b.translation();
  out.linear() = kinematics::Quaternion(a.linear()).slerp(s, kinematics::Quaternion(b.linear())).toRotationMatrix();
  return out;
}

}  // namespace

const char* toString(SessionPhase p) {
  switch (p) {
    case SessionPhase::Idle: return "idle";
    case SessionPhase::MovingIn: return "moving-in";
    case SessionPhase::Ready: return "ready";
    case SessionPhase::Operating: return "operating";
    case SessionPhase::Retracting: return "retracting";
    case SessionPhase::Stopped: return "stopped";
  }
  return "unknown";
}

const char* toString(SkillState s) {
  switch (s) {
    case SkillState::None: return "none";
    case SkillState::Requested: return "requested";
    case SkillState::Preview: return "preview";
    case SkillState::Running: return "running";
  }
  return "unknown";
}

const char* toString(SkillEnd e) {
  switch (e) {
    case SkillEnd::None: return "none";
    case SkillEnd::Completed: return "completed";
    case SkillEnd::Cancelled: return "cancelled";
    case SkillEnd::Refused: return "refused";
    case SkillEnd::Unreachable: return "unreachable";
    case SkillEnd::Collision: return "collision";
    case SkillEnd::Moved: return "moved";
    case SkillEnd::Retracted: return "retracted";
    case SkillEnd::EmergencyStop: return "emergency-stop";
  }
  return "unknown";
}

struct TeleopSession::TrackState {
  int id = 0;
  bool present = false;
  bool has_wrist = true;
  std::optional<kinematics::ArmKinematics> kinematics;
  kinematics::Transform initial_tip = kinematics::Transform::Identity(),
                        retracted_tip = kinematics::Transform::Identity();
  kinematics::Transform tip = kinematics::Transform::Identity();  // current command
  kinematics::ArmJoints joints;
  kinematics::Joints retracted_robot = kinematics::Joints::Zero();  // the robot joints of the retracted posture
  double grip = 0.0;
  kinematics::Transform motion_from = kinematics::Transform::Identity();  // start of a return to the initial posture
  kinematics::Transform phase_from = kinematics::Transform::Identity(),
                        phase_to = kinematics::Transform::Identity();  // move-in/out
  double motion_start_s = -1.0;                                        // < 0: no return in progress
  bool at_initial = false;
};

struct TeleopSession::MasterState {
  MasterConnection connection;
  SnapMode snap;
  MasterSlaveMapping mapping;
  TremorCanceller3 tremor;
  ForceFeedback force;
  kinematics::Transform stylus = kinematics::Transform::Identity();
  bool seen = false;
  bool pending_engage = false;  // connected or clutched in: reset the mapping on the next stylus sample
};

TeleopSession::TeleopSession(const model::SetUp& setup, const Program& program, double rate_hz)
    : setup_(setup), program_(program), tracks_(kMaxTracks) {
  if (program.connections.size() > static_cast<std::size_t>(kMaxMasters))
    throw std::invalid_argument("program '" + program.name + "' connects more than 4 masters");
  if (program_.options.collision_detection) collision_ = std::make_unique<collision::SetUpCollisionModel>(setup);
  if (collision_ && !program_.skill.task.empty()) {
    collision::CollisionRules contacts;
    contacts.instrument_wrist_contacts = true;
    contact_collision_ = std::make_unique<collision::SetUpCollisionModel>(setup, contacts);
  }
  for (const model::Track& t : setup.tracks) {
    TrackState& ts = tracks_[static_cast<std::size_t>(t.id - 1)];
    ts.id = t.id;
    ts.present = true;
    ts.kinematics.emplace(t.kinematics());
    ts.has_wrist = t.instrument.has_wrist;
    ts.joints.robot = t.home;
    ts.initial_tip = ts.kinematics->tipPose(ts.joints);
    const kinematics::Vector3 axis = (ts.initial_tip.translation() - t.port_mm).normalized();
    ts.retracted_tip = ts.initial_tip;
    ts.retracted_tip.translation() = t.port_mm + axis * program_.retract_depth_mm;
    ts.tip = ts.initial_tip;
    previous_joints_[static_cast<std::size_t>(t.id - 1)] = ts.joints;
  }
  for (const MasterConnection& c : program.connections) {
    for (int id : c.tracks)
      if (!tracks_[static_cast<std::size_t>(id - 1)].present)
        throw std::invalid_argument("program '" + program.name + "': master " + c.master + " drives track " +
                                    std::to_string(id) + ", which set-up '" + setup.name + "' lacks");
    masters_.push_back({c, SnapMode(c.tracks, c.first_track, program.snap), MasterSlaveMapping(program.mapping),
                        TremorCanceller3(program.tremor, rate_hz),
                        ForceFeedback(program.force_feedback, program.mapping.basis_R_phantom)});
  }
  setForceFeedback(program.options.force_feedback);
  setContactObjects({});
  contacts_on_ = program.options.virtual_contacts;
  setUpCameraFollow();
  startRetracted();
}

// Follow mode needs the camera track and its endoscope's field of view (docs/formats/instrument.md).
void TeleopSession::setUpCameraFollow() {
  const CameraSettings& cam = program_.camera;
  if (cam.mode != CameraMode::Follow) return;
  if (cam.track < 1 || cam.track > kMaxTracks || !tracks_[static_cast<std::size_t>(cam.track - 1)].present)
    throw std::invalid_argument("program '" + program_.name + "': the camera track " + std::to_string(cam.track) +
                                " is not in set-up '" + setup_.name + "'");
  const model::Track& t = setup_.track(cam.track);
  const std::optional<double> fov = cameraFieldOfViewDeg(t.instrument.name);
  if (!fov)
    throw std::invalid_argument("program '" + program_.name +
                                "': camera follow needs the field_of_view of instrument '" + t.instrument.name +
                                "' (track " + std::to_string(cam.track) + ")");
  follow_tips_.reserve(static_cast<std::size_t>(kMaxMasters));
  follow_.emplace(cam, t.port_mm, *fov, t.instrument.geometry.min_insertion_mm);
}

// The instruments are outside the situs until start(): the retracted posture must be reachable and free.
void TeleopSession::startRetracted() {
  for (TrackState& ts : tracks_) {
    if (!ts.present) continue;
    if (!solve(ts, ts.retracted_tip))
      throw std::invalid_argument("set-up '" + setup_.name + "': track " + std::to_string(ts.id) +
                                  " cannot reach its retracted posture (retract_depth_mm " +
                                  std::to_string(program_.retract_depth_mm) + ")");
    ts.retracted_robot = ts.joints.robot;
  }
  if (!collision_) return;
  collision::TrackJoints joints{};
  for (const TrackState& ts : tracks_)
    if (ts.present) joints[static_cast<std::size_t>(ts.id - 1)] = ts.joints;
  const collision::CollisionReport r = collision_->check(joints);
  if (r.collision())
    throw std::invalid_argument("set-up '" + setup_.name + "': the retracted posture collides (" +
                                collision_->partName(r.pairs.front().a) + " with " +
                                collision_->partName(r.pairs.front().b) + "); raise retract_depth_mm");
}

TeleopSession::~TeleopSession() = default;

kinematics::Transform TeleopSession::initialTip(int track) const {
  return tracks_.at(static_cast<std::size_t>(track - 1)).initial_tip;
}

kinematics::Transform TeleopSession::retractedTip(int track) const {
  return tracks_.at(static_cast<std::size_t>(track - 1)).retracted_tip;
}

std::map<int, kinematics::Joints> TeleopSession::startPostures() const {
  std::map<int, kinematics::Joints> q;
  for (const TrackState& ts : tracks_)
    if (ts.present) q[ts.id] = ts.retracted_robot;
  return q;
}

void TeleopSession::setContactObjects(const std::vector<collision::Obb>& boxes) {
  std::vector<model::PatientSurface> surfaces;
  if (setup_.patient_surface) surfaces.push_back(*setup_.patient_surface);
  contacts_ = VirtualContacts(boxes, std::move(surfaces), program_.contacts);
}

void TeleopSession::setForceFeedback(bool on) {
  for (MasterState& m : masters_) m.force.setEnabled(on);
}

void TeleopSession::setPhase(SessionPhase p, double t) {
  phase_ = p;
  phase_start_s_ = t;
  out_.flags.phase_changed = true;
}

void TeleopSession::start(double t_s) {
  if (phase_ != SessionPhase::Idle) return;
  last_t_s_ = t_s;
  for (TrackState& ts : tracks_) {
    ts.phase_from = ts.tip;
    ts.phase_to = ts.initial_tip;
  }
  setPhase(SessionPhase::MovingIn, t_s);
}

bool TeleopSession::pressed(const ConsoleInput& in, PedalRole role) {
  const bool now = in.pedals[static_cast<std::size_t>(role)];
  const bool edge = now && !pedal_was_[static_cast<std::size_t>(role)];
  pedal_was_[static_cast<std::size_t>(role)] = now;
  return edge;
}

// The orientation an instrument can take at `position`: an instrument without a wrist (the endoscope) looks along
// its shaft, so x_V is turned onto the port line (only the roll about it is free).
kinematics::Matrix3 TeleopSession::followable(const TrackState& ts, const kinematics::Vector3& position,
                                              const kinematics::Matrix3& r) {
  if (ts.has_wrist) return r;
  const kinematics::Vector3 axis = (position - ts.kinematics->trocar().port()).normalized();
  return kinematics::Quaternion::FromTwoVectors(r.col(0), axis).toRotationMatrix() * r;
}

// The snap-mode error of a master against a track: stylus and instrument orientation, the stylus' as the
// instrument could follow it.
double TeleopSession::alignmentError(const MasterState& ms, const TrackState& ts) const {
  if (!ms.seen) return kinematics::kPi;
  const kinematics::Matrix3 wanted = followable(ts, ts.tip.translation(), ms.mapping.stylusOrientation(ms.stylus));
  return kinematics::Quaternion(wanted).angularDistance(kinematics::Quaternion(ts.tip.linear()));
}

bool TeleopSession::solve(TrackState& ts, const kinematics::Transform& requested) {
  kinematics::Transform tip = requested;
  tip.linear() = followable(ts, tip.translation(), tip.linear());
  const kinematics::ArmSolution s = ts.kinematics->solve(tip, ts.joints);
  if (!s.ok) return false;
  ts.tip = tip;
  ts.joints = s.joints;
  return true;
}

void TeleopSession::stepMotion(double t, bool inward) {
  const double s = smoothProgress((t - phase_start_s_) / std::max(program_.move_in_s, 1e-6));
  for (TrackState& ts : tracks_) {
    if (!ts.present) continue;
    const kinematics::Transform target =
        inward ? interpolate(ts.retracted_tip, ts.initial_tip, s) : interpolate(ts.initial_tip, ts.retracted_tip, s);
    out_.tracks[static_cast<std::size_t>(ts.id - 1)].unreachable = !solve(ts, target);
  }
  if (s >= 1.0) setPhase(inward ? SessionPhase::Ready : SessionPhase::Idle, t);
}

// Out along each shaft: from the current tip back to retract depth beyond the port, orientation kept.
void TeleopSession::beginRetraction(double t) {
  for (TrackState& ts : tracks_) {
    if (!ts.present) continue;
    const kinematics::Vector3 port = setup_.track(ts.id).port_mm;
    ts.phase_from = ts.tip;
    ts.phase_to = ts.tip;
    ts.phase_to.translation() = port + (ts.tip.translation() - port).normalized() * program_.retract_depth_mm;
  }
  setPhase(SessionPhase::Retracting, t);
}

void TeleopSession::moveTowards(TrackState& ts, const kinematics::Transform& target, double t) {
  if (ts.motion_start_s < 0.0) {
    ts.motion_start_s = t;
    ts.motion_from = ts.tip;
  }
  const double s = smoothProgress((t - ts.motion_start_s) / std::max(program_.move_in_s, 1e-6));
  out_.tracks[static_cast<std::size_t>(ts.id - 1)].unreachable = !solve(ts, interpolate(ts.motion_from, target, s));
  ts.at_initial = s >= 1.0;
}

void TeleopSession::stepMaster(std::size_t m, const ConsoleInput& in, double dt) {
  MasterState& ms = masters_[m];
  TrackState& ts = tracks_[static_cast<std::size_t>(ms.snap.track() - 1)];
  const double error = alignmentError(ms, ts);
  ms.snap.update(SnapPedals{in.pedals[kClutch], in.pedals[kSnap]}, ts.at_initial, error);
  TrackState& target = tracks_[static_cast<std::size_t>(ms.snap.track() - 1)];  // may have switched
  out_.snap[m] = ms.snap.state();
  if (ms.snap.state() == SnapState::Returning) {
    moveTowards(target, target.initial_tip, in.t_s);
    return;
  }
  target.motion_start_s = -1.0;
  target.at_initial = false;
  if (!ms.seen) return;
  if (ms.snap.state() == SnapState::Aligning) {
    alignInstrument(target, ms, dt);
    return;
  }
  if (ms.snap.justEngaged()) ms.pending_engage = true;
  if (!ms.snap.drives()) return;
  if (ms.pending_engage) {
    ms.mapping.engage(ms.stylus, target.tip, true);
    ms.tremor.settle(ms.stylus.translation());
    ms.pending_engage = false;
  }
  kinematics::Transform filtered = ms.stylus;
  filtered.translation() = ms.tremor.step(ms.stylus.translation());
  const MappedTip cmd = ms.mapping.command(filtered, target.tip, dt);
  TrackCommand& tc = out_.tracks[static_cast<std::size_t>(target.id - 1)];
  tc.driven = true;
  if (in.masters[m].present) target.grip = in.masters[m].button ? 1.0 : 0.0;
  tc.speed_limited = cmd.speed_limited;
  tc.workspace_limited = cmd.workspace_limited;
  tc.unreachable = !solve(target, cmd.basis_T_tip);
}

// Aligning: the instrument holds its position and turns its wrist towards the stylus at the program's align
// speed, so that the switch completes with a stylus at rest as well as one the operator turns. An orientation the
// instrument cannot take stops the turn where it is; the operator then aligns the rest (the cue shows it).
void TeleopSession::alignInstrument(TrackState& ts, const MasterState& ms, double dt) {
  const double speed = program_.snap.align_speed_rad_s;
  if (speed <= 0.0) return;
  // Normalised: a tip orientation a few 1e-7 off orthonormal would otherwise grow with every turn.
  const kinematics::Quaternion from = kinematics::Quaternion(ts.tip.linear()).normalized();
  const kinematics::Quaternion to =
      kinematics::Quaternion(followable(ts, ts.tip.translation(), ms.mapping.stylusOrientation(ms.stylus)))
          .normalized();
  const double angle = from.angularDistance(to);
  if (angle < 1e-12) return;
  kinematics::Transform next = ts.tip;
  next.linear() = from.slerp(std::min(1.0, speed * dt / angle), to).normalized().toRotationMatrix();
  (void)solve(ts, next);  // unreachable: the instrument keeps its last pose (solve changes nothing)
}

// The cue of each master after the cycle's motion and gating: what the instrument and the stylus really differ by.
void TeleopSession::showAlignment() {
  for (std::size_t m = 0; m < masters_.size(); ++m) {
    const MasterState& ms = masters_[m];
    const TrackState& ts = tracks_[static_cast<std::size_t>(ms.snap.track() - 1)];
    out_.snap[m] = ms.snap.state();
    out_.master_track[m] = ms.snap.track();
    out_.alignment_error_rad[m] = alignmentError(ms, ts);
  }
}

// The camera keeps the tips of the instruments the masters drive in view (CameraFollow).
void TeleopSession::stepCameraFollow(double dt) {
  if (!follow_) return;
  const int id = program_.camera.track;
  TrackState& camera = tracks_[static_cast<std::size_t>(id - 1)];
  if (out_.tracks[static_cast<std::size_t>(id - 1)].driven) return;
  std::vector<kinematics::Vector3>& tips = follow_tips_;  // reserved: no allocation in the cycle
  tips.clear();
  for (const MasterState& ms : masters_)
    if (ms.snap.track() != id)
      tips.emplace_back(tracks_[static_cast<std::size_t>(ms.snap.track() - 1)].tip.translation());
  const kinematics::Transform next = follow_->step(camera.tip, tips, dt);
  if (next.matrix() == camera.tip.matrix()) return;
  out_.tracks[static_cast<std::size_t>(id - 1)].unreachable = !solve(camera, next);
}

// A cycle whose commands would collide keeps the previous commands of every track. The camera's follow motion
// gives way first: when only it makes the cycle collide, the camera holds and the instruments move on (else a
// camera that keeps steering into a collision would freeze the whole session).
void TeleopSession::gateCollisions() {
  if (!collision_) return;
  collision::SetUpCollisionModel& model = out_.skill.instrument_contacts ? *contact_collision_ : *collision_;
  collision::TrackJoints joints{};
  for (const TrackState& ts : tracks_)
    if (ts.present) joints[static_cast<std::size_t>(ts.id - 1)] = ts.joints;
  if (!model.collides(joints)) return;
  if (follow_) {
    const auto cam = static_cast<std::size_t>(program_.camera.track - 1);
    TrackState& camera = tracks_[cam];
    if (camera.joints.robot != previous_joints_[cam].robot) {
      joints[cam] = previous_joints_[cam];
      if (!model.collides(joints)) {
        camera.joints = previous_joints_[cam];
        camera.tip = camera.kinematics->tipPose(camera.joints);
        return;
      }
    }
  }
  out_.flags.collision_blocked = true;
  for (TrackState& ts : tracks_) {
    if (!ts.present) continue;
    ts.joints = previous_joints_[static_cast<std::size_t>(ts.id - 1)];
    ts.tip = ts.kinematics->tipPose(ts.joints);
  }
}

void TeleopSession::feedBackForces(const ConsoleInput& in, double dt) {
  for (std::size_t m = 0; m < masters_.size(); ++m) {
    MasterState& ms = masters_[m];
    const int id = ms.snap.track();
    const auto& f = in.gauge_force_n[static_cast<std::size_t>(id - 1)];
    if (!ms.snap.drives() || !f) {
      out_.master_force_n[m] = ms.force.step(kinematics::Vector3::Zero(), kinematics::Matrix3::Identity(), dt);
      continue;
    }
    const TrackState& ts = tracks_[static_cast<std::size_t>(id - 1)];
    const kinematics::Transform flange = ts.kinematics->flangePose(ts.joints.robot);
    const kinematics::Matrix3 basis_r_gauge =
        ts.kinematics->trocar().instrumentFrames(flange, ts.joints.instrument)[0].linear();
    out_.master_force_n[m] = ms.force.step(*f, basis_r_gauge, dt);
  }
  addContactForces();
}

// The virtual contacts on each driven tip, carried into the master's frame P (0_P R^T: a push of the tip along n
// is a push of the stylus along 0_P R^T n) and added to the fed-back force within the device's peak force.
void TeleopSession::addContactForces() {
  for (std::size_t m = 0; m < masters_.size(); ++m) {
    MasterState& ms = masters_[m];
    if (!contacts_on_ || !ms.snap.drives()) continue;
    const TrackState& ts = tracks_[static_cast<std::size_t>(ms.snap.track() - 1)];
    const kinematics::Vector3 f = contacts_.force(ts.tip.translation());
    out_.contact_force_n[m] = f;
    kinematics::Vector3 total = out_.master_force_n[m] + program_.mapping.basis_R_phantom.transpose() * f;
    const double peak = program_.force_feedback.peak_force_n;
    if (total.norm() > peak) total *= peak / total.norm();
    out_.master_force_n[m] = total;
  }
}

// Operating: the masters drive, or the skill holds or moves the instruments (manual input blocked).
void TeleopSession::stepOperatingPhase(const ConsoleInput& in, double dt, bool startstop) {
  const bool skill_press = pressed(in, kSkill);
  const bool snap_press = pressed(in, kSnap);
  const bool clutch_press = pressed(in, kClutch);
  if (startstop) {
    endSkill(SkillEnd::Retracted);
    for (MasterState& ms : masters_) ms.snap.disconnect();
    beginRetraction(in.t_s);
    return;
  }
  if (out_.skill.state == SkillState::None && !(skill_press && requestSkill())) {
    stepOperating(in, dt);
    return;
  }
  stepSkill(in, dt, skill_press, snap_press || clutch_press);
}

void TeleopSession::stepOperating(const ConsoleInput& in, double dt) {
  for (std::size_t m = 0; m < masters_.size(); ++m) stepMaster(m, in, dt);
  stepCameraFollow(dt);
  feedBackForces(in, dt);
}

const TeleopOutput& TeleopSession::step(const ConsoleInput& in) {
  const double dt = std::max(0.0, in.t_s - last_t_s_);
  last_t_s_ = in.t_s;
  out_.flags = {};
  out_.t_s = in.t_s;
  out_.activity = in.activity;
  for (TrackCommand& tc : out_.tracks) tc = {};
  out_.master_force_n.fill(
      kinematics::Vector3::Zero());  // Eigen vectors are not zeroed by {}: no force outside Operating
  out_.contact_force_n.fill(kinematics::Vector3::Zero());
  for (std::size_t m = 0; m < masters_.size(); ++m) {
    if (!in.masters[m].present) continue;
    masters_[m].stylus = in.masters[m].phantom_T_stylus;
    masters_[m].seen = true;
  }
  const bool estop = in.pedals[kEstop];
  const bool startstop = pressed(in, kStartStop);
  out_.flags.reset_force_offsets = pressed(in, kOffset);
  if (estop && phase_ != SessionPhase::Stopped) {
    endSkill(SkillEnd::EmergencyStop);
    setPhase(SessionPhase::Stopped, in.t_s);
    out_.flags.estop = true;
  }
  switch (phase_) {
    case SessionPhase::Idle:
    case SessionPhase::Stopped: break;
    case SessionPhase::MovingIn: stepMotion(in.t_s, true); break;
    case SessionPhase::Ready:
      if (startstop) {
        setPhase(SessionPhase::Operating, in.t_s);
        for (MasterState& ms : masters_) {
          ms.snap.connect();
          ms.pending_engage = true;
        }
      }
      break;
    case SessionPhase::Operating: stepOperatingPhase(in, dt, startstop); break;
    case SessionPhase::Retracting: stepMotion(in.t_s, false); break;
  }
  if (phase_ != SessionPhase::Stopped) gateCollisions();
  if (out_.flags.collision_blocked && out_.skill.state == SkillState::Running) endSkill(SkillEnd::Collision);
  releaseInstrumentContacts();
  showAlignment();
  for (const TrackState& ts : tracks_) {
    const auto i = static_cast<std::size_t>(std::max(ts.id, 1) - 1);
    if (!ts.present) continue;
    out_.tracks[i].present = true;
    out_.tracks[i].basis_T_tip = ts.tip;
    out_.tracks[i].joints = ts.joints;
    out_.tracks[i].grip = ts.grip;
    previous_joints_[i] = ts.joints;
  }
  out_.phase = phase_;
  return out_;
}

// The skill pedal: every master lets go and the instruments hold until the plan is offered.
bool TeleopSession::requestSkill() {
  if (program_.skill.task.empty()) return false;
  SkillStatus& st = out_.skill;
  st.state = SkillState::Requested;
  ++st.request;
  st.time_s = st.duration_s = 0.0;
  st.release_count = 0;
  for (MasterState& ms : masters_) ms.snap.disconnect();
  return true;
}

bool TeleopSession::offerSkill(std::uint32_t request, std::shared_ptr<const SkillPlan> plan) {
  if (out_.skill.state != SkillState::Requested || request != out_.skill.request || !plan) return false;
  for (const SkillTrackPlan& t : plan->tracks)
    if (t.track < 1 || t.track > kMaxTracks || !tracks_[static_cast<std::size_t>(t.track - 1)].present) return false;
  if (plan->releases() > static_cast<std::size_t>(kMaxSkillReleases)) return false;
  offered_ = std::move(plan);
  out_.skill.state = SkillState::Preview;
  out_.skill.duration_s = offered_->duration();
  return true;
}

void TeleopSession::refuseSkill(std::uint32_t request) {
  if (out_.skill.state == SkillState::Requested && request == out_.skill.request) endSkill(SkillEnd::Refused);
}

void TeleopSession::stepSkill(const ConsoleInput& in, double dt, bool skill_press, bool cancel_press) {
  if (cancel_press) {
    endSkill(SkillEnd::Cancelled);
    return;
  }
  if (out_.skill.state == SkillState::Preview && skill_press) confirmSkill();
  if (out_.skill.state == SkillState::Running) runSkill(in, dt);
}

// Confirmed: the plan starts where the instruments hold (they have not moved since the request).
void TeleopSession::confirmSkill() {
  for (const SkillTrackPlan& t : offered_->tracks) {
    const TrackState& ts = tracks_[static_cast<std::size_t>(t.track - 1)];
    if ((ts.tip.translation() - t.tip.front().translation()).norm() > program_.skill.start_tolerance_mm) {
      endSkill(SkillEnd::Moved, t.track);
      return;
    }
  }
  execution_.emplace(offered_, program_.skill.execution);
  out_.skill.instrument_contacts = offered_->instrument_contacts && contact_collision_ != nullptr;
  out_.skill.state = SkillState::Running;
}

void TeleopSession::runSkill(const ConsoleInput& in, double dt) {
  execution_->step(dt, in.gauge_force_n);
  SkillStatus& st = out_.skill;
  st.time_s = execution_->time();
  const std::vector<ReleaseOutcome>& releases = execution_->releases();
  st.release_count = static_cast<int>(releases.size());
  std::copy(releases.begin(), releases.end(), st.releases.begin());
  for (const SkillTrackPlan& t : offered_->tracks) {
    TrackState& ts = tracks_[static_cast<std::size_t>(t.track - 1)];
    TrackCommand& tc = out_.tracks[static_cast<std::size_t>(t.track - 1)];
    tc.skill = true;
    if (!solve(ts, execution_->tip(t.track))) {
      tc.unreachable = true;
      endSkill(SkillEnd::Unreachable, t.track);
      return;
    }
    ts.grip = execution_->grip(t.track);
  }
  if (execution_->done()) endSkill(SkillEnd::Completed);
}

// After a skill whose wrists may touch: the strict rules again once the instruments are apart (until then the
// masters may move them, with the skill's rules).
void TeleopSession::releaseInstrumentContacts() {
  if (!out_.skill.instrument_contacts || out_.skill.state == SkillState::Running) return;
  collision::TrackJoints joints{};
  for (const TrackState& ts : tracks_)
    if (ts.present) joints[static_cast<std::size_t>(ts.id - 1)] = ts.joints;
  if (!collision_->collides(joints)) out_.skill.instrument_contacts = false;
}

// Back to the masters in snap mode: each aligns with its manipulator before it drives (not after a retraction
// or an emergency stop, which end the operation).
void TeleopSession::endSkill(SkillEnd how, int track) {
  SkillStatus& st = out_.skill;
  if (st.state == SkillState::None) return;
  st.state = SkillState::None;
  st.last_end = how;
  st.end_track = track;
  execution_.reset();
  offered_.reset();
  if (how == SkillEnd::Retracted || how == SkillEnd::EmergencyStop) return;
  for (MasterState& ms : masters_) ms.snap.align();
}

}  // namespace aramis::teleop
