#pragma once
// ControlUnit (thesis 3.5, docs/architecture.md "Threads", docs/control.md):
// owns the set-up and the device models and runs the real-time loops: one thread
// per robot link (period robotThreadPeriod(controller cycle): 3 ms for a 7.11 ms
// controller), one per PHANToM at 1 kHz at lower priority. Threads exchange data
// only through single-writer seqlocks (latest value): commanded joints in, measured
// joints and stylus states out; no locks or allocation inside the loops.
//
// Safety: every robot thread limits its command to the joint limits and to the
// joint speed limits per controller cycle, asks the cycle gate (collision check on
// the commanded joints of all tracks) before each tick, and halts on the central
// stop: emergencyStop() (any thread, also the gate or a link fault) makes every
// robot thread bring its link to the safe state (END, servos off) at its next
// wake-up, that is within one robot-thread period.
//
// Force acquisition (thesis 2.6, 3.4.1 "Measure Forces"): one thread polls the
// attached ForceSensor (UdpForceSensor fed by aramis-forced) every force period
// and publishes each instrument's calibrated force with a feedback gain through a
// single-writer seqlock. A reading older than the silence limit is invalid; while
// invalid the gain ramps down to 0 over fade_s (the last force fades out), and
// back up when readings return. The link going silent and coming back is logged.
//
// Set-points on the controller's clock (docs/control.md): play() hands the robot threads a trajectory::JointTrajectory
// that each samples itself at the controller time of the cycle its command will be used in
// (hal::Robot::commandCycle() since the trajectory was taken up, times the controller cycle), so every controller
// cycle gets the same step of a constant-speed motion whatever the phase of the robot thread. The unit keeps every
// trajectory it was given alive until stop(); a loop reads one atomic pointer per tick (acquire) and never locks.
// TrajectoryPlayer (trajectory_player.hpp) is the front end.
//
// Instruments (docs/control.md "Instruments"): an attached hal::Instrument is driven by the robot thread of its
// track, not by a loop of its own. Its command goes through the same tick as the robot's: the collision gate checks
// the robot and instrument joints of one command together (a wrist or jaw command that collides is never given, nor
// one that only collides with the robot posture it goes with), the instrument gets it only when the robot's link
// sent its part, and the central stop ends both in the same tick. The servo link must then answer within a tick
// like the robot's (the simulated instrument is a computation). commandInstrument() in, RobotSample's instrument
// joints out, through the same single-writer seqlocks as the robot joints.
//
// Recording: an attached storage::Recorder gets one sample per robot-thread tick
// of each track (measured robot and instrument joints and tip pose, commanded-joint flag bits, the
// track's force and the current-activity annotation); its writer thread is the
// unit's recorder thread, stopped (drained) by stop() after the loops ended.
#include <array>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "aramis/collision/collision_model.hpp"
#include "aramis/concurrency/seqlock.hpp"
#include "aramis/control/loop_timing.hpp"
#include "aramis/hal/force_sensor.hpp"
#include "aramis/hal/instrument.hpp"
#include "aramis/hal/phantom_device.hpp"
#include "aramis/hal/robot.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/storage/recorder.hpp"
#include "aramis/trajectory/trajectory_executor.hpp"

namespace aramis::control {

using JointArray = std::array<double, kinematics::kRobotDof>;
// An instrument's servo joints in hal::InstrumentServos order: shaft roll, wrist, finger 1, finger 2 (rad).
using InstrumentArray = std::array<double, 4>;

struct InstrumentCommand {
  InstrumentArray q{};
  std::uint64_t seq = 0;  // commandInstrument() calls so far on the track
  bool valid = false;
};

struct JointCommand {
  JointArray q{};
  std::uint64_t seq = 0;  // command() calls so far on the track
  bool valid = false;
};

// What a robot thread publishes after every tick.
struct RobotSample {
  JointArray measured{};   // the controller's latest joints
  JointArray commanded{};  // the command sent (after limiting and gating)
  std::uint64_t ticks = 0;
  std::uint64_t controller_cycle = 0;
  std::uint32_t lost = 0, late = 0;
  std::uint64_t idle = 0;  // controller cycles without a command, as the controller reports them (CycleResult)
  hal::LinkState link = hal::LinkState::Disconnected;
  bool running = false;
  // Trajectory playback (play()): its id (0: none, the command() path), the controller cycle the sent command is
  // used in, and the index of that set-point in controller cycles since the trajectory was taken up.
  std::uint64_t playback = 0;
  std::uint64_t command_cycle = 0;
  std::uint64_t playback_cycle = 0;
  // The track's instrument (has_instrument: one is attached and driven): read back this tick, and the command it
  // was last given (after clamping to the description's ranges and gating).
  bool has_instrument = false;
  InstrumentArray instrument_measured{};
  InstrumentArray instrument_commanded{};
  std::uint64_t playback_length = 0;  // index of the trajectory's last set-point (its duration in controller cycles)
  bool playback_done = false;         // the last set-point was sent; it holds from then on
};

struct PhantomSample {
  double t_s = 0.0;
  std::array<double, 16> pose{};  // stylus in frame P, column-major 4x4, mm
  std::array<double, 3> joints_rad{};
  bool button = false, in_inkwell = false;
  std::uint64_t frame = 0;
  std::int64_t published_ns = 0;  // monotonicNs() when the PHANToM thread published it (latency measurements)
};

struct ForceCommand {
  std::array<double, 3> force_N{};
};

// The per-cycle check of the commanded joints of all tracks: "" to go on, else the reason to stop everything.
class CycleGate {
 public:
  virtual ~CycleGate() = default;
  virtual std::string check(const collision::TrackJoints& commanded) = 0;
  // Whether a wrist may touch another instrument in the checks that follow (the contacts a running skill's
  // instantiation allowed, ControlUnit::allowInstrumentContacts); gates without such a rule ignore it.
  virtual void allowInstrumentContacts(bool /*allowed*/) {}
};

// The collision gate: SetUpCollisionModel::collides on the commanded joints, robot and instrument (tracks without a
// driven instrument: instrument joints 0). One per robot thread (the model is a workspace, not thread-safe).
class CollisionGate final : public CycleGate {
 public:
  explicit CollisionGate(const model::SetUp& setup, const collision::CollisionRules& rules = {});
  std::string check(const collision::TrackJoints& commanded) override;
  void allowInstrumentContacts(bool allowed) override { contacts_ = allowed; }

 private:
  collision::SetUpCollisionModel model_, contacts_model_;  // the rules, and the rules with wrist contacts allowed
  collision::CollisionReport report_;
  bool contacts_ = false;
};

// What the force-acquisition thread publishes per instrument (1..4).
struct ForceSample {
  std::array<double, 3> force_N{};  // gauge frame G: the latest valid reading (held while it fades out)
  double gain = 0.0;                // feedback gain 0..1: multiply force_N by it before feeding it back
  double t_s = 0.0;                 // sender clock of the reading
  std::uint32_t seq = 0;
  bool valid = false;  // a reading within the silence limit
};

// A force sample as format 1 has forces: in the basis frame, f_0 = basis_R_G f_G with G the instrument frame
// after its roll at joints q (docs/kinematics.md "Force transformation"), times the feedback gain.
kinematics::Vector3 basisForce(const kinematics::ArmKinematics& arm, const kinematics::ArmJoints& q,
                               const ForceSample& f);

struct ForceLinkOptions {
  std::chrono::nanoseconds period{1000000};  // the force-acquisition thread's period
  double silence_s = 0.05;                   // no reading for this long: forces invalid, feedback fades out
  double fade_s = 0.25;                      // gain ramp 0 <-> 1 (fade-out on silence, fade-in on return)
  int priority = 60;                         // SCHED_FIFO priority, below the PHANToM threads
};

using GateFactory = std::function<std::unique_ptr<CycleGate>()>;

struct ControlUnitOptions {
  bool realtime = true;  // ask for SCHED_FIFO
  int robot_priority = 80;
  int phantom_priority = 70;                 // lower than the robot threads
  bool lock_memory = true;                   // mlockall where permitted
  std::chrono::nanoseconds robot_period{0};  // 0: robotThreadPeriod(the link's controller cycle)
  std::chrono::nanoseconds phantom_period{1000000};
  double speed_margin = 0.95;  // fraction of the joint speed limit a robot thread allows per controller cycle
  std::function<void(const std::string&)> log;  // default: stderr, "aramis: " prefix
};

class ControlUnit {
 public:
  explicit ControlUnit(model::SetUp setup, ControlUnitOptions options = {});
  ~ControlUnit();
  ControlUnit(const ControlUnit&) = delete;
  ControlUnit& operator=(const ControlUnit&) = delete;

  const model::SetUp& setup() const { return setup_; }

  // Before start(): the link of a track (connected, servos on) and the PHANToMs (opened).
  void attachRobot(int track, std::unique_ptr<hal::Robot> robot);
  void attachPhantom(std::unique_ptr<hal::PhantomDevice> device);
  // The instrument servo link of a track: owned here, driven by the track's robot thread (a track without a robot
  // leaves its instrument alone).
  void attachInstrument(int track, std::unique_ptr<hal::Instrument> instrument);
  // nullptr when the track has none. While the unit runs only description() may be called: use
  // commandInstrument() and robot(track)'s instrument joints.
  hal::Instrument* instrument(int track) const;
  void setGate(GateFactory factory);  // called once per robot thread at start(); empty: no gating
  void useCollisionGate(const collision::CollisionRules& rules = {});  // setGate with a CollisionGate of the set-up
  // Before start(): the force sensor the force-acquisition thread polls (at most one).
  void attachForceSensor(std::unique_ptr<hal::ForceSensor> sensor, ForceLinkOptions options = {});
  hal::ForceSensor* forceSensor() const { return force_sensor_.get(); }
  // Before start(): the recorder fed from the robot threads (one producer per track it is configured with).
  void attachRecorder(std::unique_ptr<storage::Recorder> recorder);
  storage::Recorder* recorder() const { return recorder_.get(); }

  void start();  // starts every thread; each robot thread calls startRealTime() on its link
  void stop();   // ends real-time mode on every link (not a fault) and joins; idempotent
  // The central stop: callable from any thread, never blocks, idempotent (the first reason is kept).
  void emergencyStop(std::string_view reason) noexcept;
  bool emergencyStopped() const { return estop_.load(std::memory_order_acquire); }
  std::string stopReason() const;
  // Joins the robot threads once they halted (after emergencyStop or a link fault); PHANToM threads keep running
  // until stop().
  void waitRobotsHalted();

  // Exchange. command(): one writer thread per track; setForce(): one writer per PHANToM.
  void command(int track, const kinematics::Joints& q);
  // The track's instrument joints (one writer thread per track), taken up by its robot thread like command().
  void commandInstrument(int track, const hal::InstrumentServos& q);
  // After start(), any thread: every track the trajectory drives (each needs a robot) plays it from the robot
  // thread's next tick, replacing what it played or was commanded; after the end its last set-point holds. The
  // limits and the gate apply as to command(). Returns the playback id (> 0) that RobotSample::playback shows.
  std::uint64_t play(std::shared_ptr<const trajectory::JointTrajectory> trajectory);
  // The tracks still playing `id` leave it at their next tick and hold the last command sent; a command() given
  // after that moves them again (commands given before play() are not taken up again).
  void cancelPlayback(std::uint64_t id);
  RobotSample robot(int track) const;
  void setForce(std::size_t phantom, const kinematics::Vector3& force_N);
  PhantomSample phantom(std::size_t index) const;
  std::string phantomName(std::size_t index) const;  // the device's name ("phantom-right")
  // The force exchange (any thread); an instrument outside 1..4 or without a sensor gives an invalid sample.
  ForceSample force(int instrument) const;
  // What force feedback should use for an instrument: its force times the gain, nothing once the gain is 0.
  std::optional<kinematics::Vector3> feedbackForce(int instrument) const;
  bool forceLinkSilent() const { return force_silent_.load(std::memory_order_acquire); }
  // The offset-reset pedal: the force thread asks the sensor to zero its offsets (any thread, never blocks).
  // Any thread: the collision gate lets a wrist touch another instrument from now on (a skill that ties a thread
  // round a jaw, as its instantiation allowed), or no longer. Read by each robot thread before its check.
  void allowInstrumentContacts(bool allowed) noexcept { contacts_.store(allowed, std::memory_order_release); }
  bool instrumentContactsAllowed() const noexcept { return contacts_.load(std::memory_order_acquire); }
  void resetForceOffsets() noexcept { force_reset_.store(true, std::memory_order_release); }
  // How many offset resets the force thread has handed to the sensor.
  std::uint64_t forceOffsetResets() const { return force_resets_.load(std::memory_order_acquire); }
  // The current-activity annotation recorded with every sample (fig. 3.19), any thread.
  void setActivity(int activity) noexcept { activity_.store(activity, std::memory_order_relaxed); }
  // The track's commanded grip (0 open .. 1 closed), recorded with its samples; any thread. The jaw angles alone do
  // not say what grip was meant, so whoever commands the gripper says what it commanded.
  void setGrip(int track, double grip);
  std::size_t phantomCount() const { return phantoms_.size(); }
  std::vector<int> tracks() const;

  // After stop() or waitRobotsHalted(): loop periods of each thread.
  PeriodSummary robotPeriods(int track) const;
  PeriodSummary phantomPeriods(std::size_t index) const;
  PeriodSummary robotPeriodsAll() const;  // every robot thread's periods together
  PeriodSummary phantomPeriodsAll() const;
  // "fifo" when every thread got SCHED_FIFO, else "other" (after start()).
  std::string sched() const;
  hal::Robot& link(int track);

 private:
  struct RobotSlot;
  struct PhantomSlot;
  struct Playback;
  struct PlayState;
  kinematics::Joints target(RobotSlot& slot, PlayState& play, const kinematics::Joints& sent, double cycle_s,
                            RobotSample& sample);
  InstrumentArray instrumentTarget(RobotSlot& slot, PlayState& play, const RobotSample& sample) const;
  bool gateAllows(RobotSlot& slot, const kinematics::Joints& q, const InstrumentArray& qi, collision::TrackJoints& all,
                  RobotSample& scratch);
  bool driveInstrument(RobotSlot& slot, const InstrumentArray& qi, bool write, RobotSample& sample);
  void robotLoop(RobotSlot& slot);
  void phantomLoop(PhantomSlot& slot);
  void forceLoop();
  void record(RobotSlot& slot, const RobotSample& sample, std::int64_t t0_ns);
  RobotSlot& slot(int track) const;
  void log(const std::string& line) const;

  model::SetUp setup_;
  ControlUnitOptions options_;
  std::atomic<bool> contacts_{false};
  GateFactory gate_factory_;
  std::vector<std::unique_ptr<RobotSlot>> robots_;
  std::vector<std::unique_ptr<PhantomSlot>> phantoms_;
  std::vector<std::pair<int, std::unique_ptr<hal::Instrument>>> instruments_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> estop_{false};
  std::atomic<bool> reason_ready_{false};
  std::array<char, 256> reason_{};
  std::atomic<int> not_fifo_{0};
  static constexpr int kForceInstruments = 4;
  std::unique_ptr<hal::ForceSensor> force_sensor_;
  ForceLinkOptions force_options_;
  std::unique_ptr<concurrency::Seqlock<ForceSample>[]> forces_;  // index = instrument (0 unused)
  std::thread force_thread_;
  std::atomic<bool> force_silent_{false};
  std::atomic<bool> force_reset_{false};
  std::atomic<std::uint64_t> force_resets_{0};
  std::atomic<int> activity_{0};
  std::unique_ptr<storage::Recorder> recorder_;
  std::mutex playback_mutex_;  // play() and cancelPlayback() against each other and stop(); never in a loop
  std::vector<std::unique_ptr<const Playback>> playbacks_;  // every trajectory given, alive until stop()
  std::uint64_t playback_ids_ = 0;
  bool started_ = false;
};

}  // namespace aramis::control
