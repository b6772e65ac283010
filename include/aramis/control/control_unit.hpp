#pragma once
// ControlUnit (thesis 3.5, design.md "ControlUnit and threads", docs/control.md):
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
#include <array>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "aramis/collision/collision_model.hpp"
#include "aramis/concurrency/seqlock.hpp"
#include "aramis/control/loop_timing.hpp"
#include "aramis/hal/instrument.hpp"
#include "aramis/hal/phantom_device.hpp"
#include "aramis/hal/robot.hpp"
#include "aramis/model/setup.hpp"

namespace aramis::control {

using JointArray = std::array<double, kin::kRobotDof>;

struct JointCommand {
  JointArray q{};
  bool valid = false;
};

// What a robot thread publishes after every tick.
struct RobotSample {
  JointArray measured{};   // the controller's latest joints
  JointArray commanded{};  // the command sent (after limiting and gating)
  std::uint64_t ticks = 0;
  std::uint64_t controller_cycle = 0;
  std::uint32_t lost = 0, late = 0;
  hal::LinkState link = hal::LinkState::Disconnected;
  bool running = false;
};

struct PhantomSample {
  double t_s = 0.0;
  std::array<double, 16> pose{};  // stylus in frame P, column-major 4x4, mm
  std::array<double, 3> joints_rad{};
  bool button = false, in_inkwell = false;
  std::uint64_t frame = 0;
};

struct ForceCommand {
  std::array<double, 3> force_N{};
};

// The per-cycle check of the commanded joints of all tracks: "" to go on, else the reason to stop everything.
class CycleGate {
 public:
  virtual ~CycleGate() = default;
  virtual std::string check(const collision::TrackJoints& commanded) = 0;
};

// The collision gate: SetupCollisionModel::collides on the commanded joints (instrument joints at 0 until the
// instrument links fill them). One per robot thread (the model is a workspace, not thread-safe).
class CollisionGate final : public CycleGate {
 public:
  explicit CollisionGate(const SetUp& setup, collision::CollisionRules rules = {});
  std::string check(const collision::TrackJoints& commanded) override;

 private:
  collision::SetupCollisionModel model_;
  collision::CollisionReport report_;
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
  explicit ControlUnit(SetUp setup, ControlUnitOptions options = {});
  ~ControlUnit();
  ControlUnit(const ControlUnit&) = delete;
  ControlUnit& operator=(const ControlUnit&) = delete;

  const SetUp& setup() const { return setup_; }

  // Before start(): the link of a track (connected, servos on) and the PHANToMs (opened).
  void attachRobot(int track, std::unique_ptr<hal::Robot> robot);
  void attachPhantom(std::unique_ptr<hal::PhantomDevice> device);
  // The instrument servo link of a track: owned here; driven by the instrument branch's loop (not yet a thread).
  void attachInstrument(int track, std::unique_ptr<hal::Instrument> instrument);
  hal::Instrument* instrument(int track) const;  // nullptr when the track has none
  void setGate(GateFactory factory);             // called once per robot thread at start(); empty: no gating
  void useCollisionGate();                       // setGate with a CollisionGate of the set-up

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
  void command(int track, const kin::Joints& q);
  RobotSample robot(int track) const;
  void setForce(std::size_t phantom, const kin::Vector3& force_N);
  PhantomSample phantom(std::size_t index) const;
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
  void robotLoop(RobotSlot& slot);
  void phantomLoop(PhantomSlot& slot);
  RobotSlot& slot(int track) const;
  void log(const std::string& line) const;

  SetUp setup_;
  ControlUnitOptions options_;
  GateFactory gate_factory_;
  std::vector<std::unique_ptr<RobotSlot>> robots_;
  std::vector<std::unique_ptr<PhantomSlot>> phantoms_;
  std::vector<std::pair<int, std::unique_ptr<hal::Instrument>>> instruments_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> estop_{false};
  std::atomic<bool> reason_ready_{false};
  std::array<char, 256> reason_{};
  std::atomic<int> not_fifo_{0};
  bool started_ = false;
};

}  // namespace aramis::control
