#pragma once
// The online cycle of thesis 3.4.1 for one program on one set-up, as a pure
// per-cycle computation (no I/O, no threads): stylus poses and pedal states in,
// instrument poses, robot and instrument joints and master forces out. The same
// object runs behind the GUI, `aramis-cli teleop` and the ControlUnit binding;
// the caller sends the joints to the robots (or only to the simulation).
//
// Phases:
//   Idle --start()--> MovingIn: the instruments are inserted along their shafts
//       from the retracted posture to their initial posture (the set-up's home)
//   MovingIn --done--> Ready
//   Ready --startstop press--> Operating: the masters connect; each clutches in
//       when its stylus is aligned with its instrument (snap mode, 3.4.2)
//   Operating --startstop press--> Retracting --done--> Idle
//   any --estop pressed--> Stopped: every command frozen, emergencyStop() reported;
//       the caller halts every robot within one cycle and switches the servos off.
// The skill pedal while operating (docs/teleop.md "The knot on a foot switch", thesis 5.7.6): every master lets go
// and the instruments hold (Requested) while the caller instantiates the program's skill at their poses and offers
// the plan (offerSkill) or refuses (refuseSkill); the preview waits for the skill pedal again (Preview), then the
// session plays the plan on the instruments (Running: manual input blocked, trocar IK and collision gating as
// ever, grippers opening on the measured force). The clutch or the snap pedal cancels at any of these steps (the
// instruments hold where they are). Afterwards every master aligns in snap mode before it drives again. The emergency
// stop and the startstop pedal work throughout. Per cycle in Operating: tremor cancellation on the stylus position, the
// master-slave mapping with speed and workspace limits, trocar and robot IK, and
// collision gating: a cycle whose commands would collide (or that cannot be
// solved) keeps the previous commands and is flagged.
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aramis/collision/collision_model.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/teleop/camera_follow.hpp"
#include "aramis/teleop/program.hpp"

namespace aramis::teleop {

inline constexpr int kMaxMasters = 4;
inline constexpr int kMaxTracks = collision::kMaxTracks;
inline constexpr int kMaxSkillReleases = 4;

enum class SessionPhase { Idle, MovingIn, Ready, Operating, Retracting, Stopped };
const char* toString(SessionPhase p);

struct MasterInput {
  bool present = false;  // a stylus sample this cycle (else the last one holds)
  kinematics::Transform phantom_T_stylus = kinematics::Transform::Identity();
  bool button = false;
};

struct ConsoleInput {
  double t_s = 0.0;
  std::array<MasterInput, kMaxMasters> masters{};                              // in the program's connection order
  std::array<bool, kPedalRoles> pedals{};                                      // by PedalRole
  std::array<std::optional<kinematics::Vector3>, kMaxTracks> gauge_force_n{};  // by track id - 1
  int activity = 0;                                                            // current-activity annotation (3.4.1)
};

struct TrackCommand {
  bool present = false;  // the set-up has this track
  kinematics::Transform basis_T_tip = kinematics::Transform::Identity();
  kinematics::ArmJoints joints;
  bool driven = false;  // a master drives it this cycle
  double grip = 0.0;    // 0 open, 1 closed: the stylus button of the driving master
  bool speed_limited = false, workspace_limited = false;
  bool unreachable = false;  // IK failed: the previous command holds
  bool skill = false;        // the skill moves it this cycle
};

enum class SkillState { None, Requested, Preview, Running };
// How the last skill ended: run to its end, cancelled (clutch or snap pedal), refused by the instantiation, a plan pose
// the instrument cannot reach, a cycle that would collide, an instrument no longer at the plan's start on confirming,
// the startstop pedal (retraction), the emergency stop.
enum class SkillEnd { None, Completed, Cancelled, Refused, Unreachable, Collision, Moved, Retracted, EmergencyStop };
const char* toString(SkillState s);
const char* toString(SkillEnd e);

struct SkillStatus {
  SkillState state = SkillState::None;
  std::uint32_t request = 0;              // the number of the latest request: offerSkill/refuseSkill answer this one
  double time_s = 0.0, duration_s = 0.0;  // of the plan offered or running
  SkillEnd last_end = SkillEnd::None;
  int end_track = 0;                                         // the track that ended it (unreachable, collision, moved)
  std::array<ReleaseOutcome, kMaxSkillReleases> releases{};  // of the run now or the last one
  int release_count = 0;
  // The collision gate lets a wrist touch another instrument: while a plan that allows it runs, and after it
  // until the instruments are apart (the caller tells the robots' gate: ControlUnit::allowInstrumentContacts).
  bool instrument_contacts = false;
};

struct CycleFlags {
  bool collision_blocked = false;    // the cycle's commands would collide: previous commands hold
  bool estop = false;                // emergency stop: the caller halts every robot now
  bool reset_force_offsets = false;  // the offset pedal was pressed this cycle
  bool phase_changed = false;
};

struct TeleopOutput {
  double t_s = 0.0;
  SessionPhase phase = SessionPhase::Idle;
  std::array<TrackCommand, kMaxTracks> tracks{};
  std::array<kinematics::Vector3, kMaxMasters> master_force_n{};   // frame P of each master: fed back + contact
  std::array<kinematics::Vector3, kMaxMasters> contact_force_n{};  // the virtual contacts' part, basis frame
  std::array<SnapState, kMaxMasters> snap{};
  // The snap-mode cue: the angle between each master's stylus (MasterSlaveMapping::stylusOrientation) and the
  // instrument it drives or is about to drive, after this cycle's motion (pi before its first stylus sample).
  std::array<double, kMaxMasters> alignment_error_rad{};
  std::array<int, kMaxMasters> master_track{};  // the manipulator each master drives or is about to drive
  CycleFlags flags;
  SkillStatus skill;
  int activity = 0;
};

class TeleopSession {
 public:
  // `rate_hz`: the rate step() is called at (the PHANToM servo rate, 1 kHz).
  TeleopSession(const model::SetUp& setup, const Program& program, double rate_hz = 1000.0);
  ~TeleopSession();
  TeleopSession(const TeleopSession&) = delete;
  TeleopSession& operator=(const TeleopSession&) = delete;

  // The GUI's Start button (or the CLI before t = 0): begin moving into the situs.
  void start(double t_s);
  const TeleopOutput& step(const ConsoleInput& in);
  void setForceFeedback(bool on);  // switchable while running
  // Virtual contacts (docs/teleop.md "Virtual contacts"): the patient's surface of the set-up and these obstacle
  // boxes (the scene's objects, basis frame), felt at the masters while `on` (switchable while running; the
  // program's options.virtual_contacts at the start).
  void setContactObjects(const std::vector<collision::Obb>& boxes);
  void setVirtualContacts(bool on) { contacts_on_ = on; }
  bool virtualContacts() const { return contacts_on_; }

  // The skill's answers, from the thread that steps the session. offerSkill takes a plan for the current request
  // (false, and nothing changes, for a stale request or a plan whose tracks the set-up lacks); refuseSkill hands
  // back to the masters; cancelSkill ends a request, a preview or a run (the instruments hold).
  bool offerSkill(std::uint32_t request, std::shared_ptr<const SkillPlan> plan);
  void refuseSkill(std::uint32_t request);
  void cancelSkill() { endSkill(SkillEnd::Cancelled); }

  SessionPhase phase() const { return phase_; }
  const TeleopOutput& last() const { return out_; }
  const Program& program() const { return program_; }
  double retractDepthMm() const { return program_.retract_depth_mm; }
  // Commands of a track at its initial (home) and retracted postures, for tests and views.
  kinematics::Transform initialTip(int track) const;
  kinematics::Transform retractedTip(int track) const;
  // Where the robots must stand before start(): every track's robot joints at its retracted posture.
  std::map<int, kinematics::Joints> startPostures() const;

 private:
  struct TrackState;
  struct MasterState;

  void setPhase(SessionPhase p, double t);
  void startRetracted();
  void stepMotion(double t, bool inward);
  void beginRetraction(double t);
  void stepOperating(const ConsoleInput& in, double dt);
  void stepMaster(std::size_t m, const ConsoleInput& in, double dt);
  void alignInstrument(TrackState& ts, const MasterState& ms, double dt);
  void showAlignment();
  void stepCameraFollow(double dt);
  void setUpCameraFollow();
  void moveTowards(TrackState& ts, const kinematics::Transform& target, double dt);
  bool solve(TrackState& ts, const kinematics::Transform& tip);
  static kinematics::Matrix3 followable(const TrackState& ts, const kinematics::Vector3& position,
                                        const kinematics::Matrix3& r);
  double alignmentError(const MasterState& ms, const TrackState& ts) const;
  void gateCollisions();
  void releaseInstrumentContacts();
  void feedBackForces(const ConsoleInput& in, double dt);
  void addContactForces();
  bool pressed(const ConsoleInput& in, PedalRole role);
  bool requestSkill();
  void stepSkill(const ConsoleInput& in, double dt, bool skill_press, bool cancel_press);
  void confirmSkill();
  void runSkill(const ConsoleInput& in, double dt);
  void endSkill(SkillEnd how, int track = 0);
  void stepOperatingPhase(const ConsoleInput& in, double dt, bool startstop);

  const model::SetUp& setup_;
  Program program_;
  std::unique_ptr<collision::SetUpCollisionModel> collision_;
  std::unique_ptr<collision::SetUpCollisionModel> contact_collision_;  // wrist contacts allowed (a skill's)
  VirtualContacts contacts_;
  bool contacts_on_ = false;
  std::optional<CameraFollow> follow_;  // program camera mode "follow"
  std::vector<kinematics::Vector3> follow_tips_;
  std::vector<TrackState> tracks_;  // by track id - 1 (absent ids have present = false)
  std::vector<MasterState> masters_;
  SessionPhase phase_ = SessionPhase::Idle;
  double phase_start_s_ = 0.0, last_t_s_ = 0.0;
  std::array<bool, kPedalRoles> pedal_was_{};
  std::array<kinematics::ArmJoints, kMaxTracks> previous_joints_{};
  std::shared_ptr<const SkillPlan> offered_;
  std::optional<SkillExecution> execution_;
  TeleopOutput out_;
};

}  // namespace aramis::teleop
