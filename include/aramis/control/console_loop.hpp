#pragma once
// ConsoleLoop (thesis 3.4.1, docs/teleop.md "The live console"): the master console in the loop. A real-time
// thread steps a teleop::TeleopSession at the session rate (1 kHz) with
//   - the masters: the latest stylus sample of each program connection's PHANToM, read from the running
//     ControlUnit's PHANToM threads (real devices through the kernel driver, or simulated ones: scripted or driven
//     by hand, hal::HandStylus);
//   - the pedals: every given pedal source (a USB foot switch through evdev, the GUI's on-screen and keyboard
//     pedals) OR-ed by the program's pedal names;
//   - the measured forces ("measure forces": TeleopLink::takeForces);
// streams every cycle to the robots through the TeleopLink and sends each master the session's force
// (ControlUnit::setForce: the PHANToM thread displays it in its next servo frame).
//
// The loop thread owns the session and the link between start() and stop(); other threads talk to it only through
// atomics (requests) and a mutex-guarded snapshot that the loop updates with try_lock (it never waits for a
// reader). Latency: from the PHANToM thread's publication of the newest stylus sample the cycle used to the return
// of the joint command to the robot threads, over the cycles in which a master drives a manipulator.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "aramis/control/loop_timing.hpp"
#include "aramis/hal/foot_pedals.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/teleop/teleop_session.hpp"

namespace aramis::control {

class ControlUnit;
class TeleopLink;

struct ConsoleLoopOptions {
  std::chrono::nanoseconds period{1000000};  // the session rate (the TeleopSession's rate_hz)
  bool realtime = true;                      // ask for SCHED_FIFO
  int priority = 75;                         // between the PHANToM (70) and the robot threads (80)
  std::function<void(const std::string&)> log = [](const std::string&) {};
  // The run (format 1) of the operating phase: one row per track every `record_every_s` (0: none), the measured
  // forces included (the rows grow amortised: an allocation now and then, as the link's own run does).
  double record_every_s = 0.0;
};

// What the GUI shows of the running console (copied out whole).
struct ConsoleSnapshot {
  teleop::TeleopOutput out;                                        // the last cycle as the robots did it
  std::array<teleop::MasterInput, teleop::kMaxMasters> masters{};  // the styli the session saw
  std::array<bool, teleop::kPedalRoles> pedals{};                  // by role, after OR-ing the sources
  std::array<std::optional<kinematics::Vector3>, teleop::kMaxTracks> gauge_force_n{};  // the measured forces used
  std::uint64_t cycles = 0;
};

class ConsoleLoop {
 public:
  // `unit`: the running unit whose PHANToMs are the masters (by the device names of the program's connections;
  // std::invalid_argument naming the master when the unit has no such PHANToM). `pedals`: sources to OR (each may
  // lack some names). The session must be Idle; start() starts it.
  ConsoleLoop(teleop::TeleopSession& session, TeleopLink& link, ControlUnit& unit,
              const std::vector<const hal::FootPedals*>& pedals, ConsoleLoopOptions options = {});
  ~ConsoleLoop();  // stop()
  ConsoleLoop(const ConsoleLoop&) = delete;
  ConsoleLoop& operator=(const ConsoleLoop&) = delete;

  void start();  // session.start(0) and the thread
  void stop();   // joins the thread; the session and link are the caller's again

  // Any thread, while running.
  ConsoleSnapshot snapshot() const;
  void setActivity(int code) { activity_.store(code, std::memory_order_relaxed); }
  void setForceFeedback(bool on) { feedback_.store(on ? 1 : 0, std::memory_order_release); }
  void setVirtualContacts(bool on) { contacts_.store(on ? 1 : 0, std::memory_order_release); }
  void requestRetract() { retract_.store(true, std::memory_order_release); }      // the Stop button
  void requestEmergencyStop() { estop_.store(true, std::memory_order_release); }  // the red button
  // The skill's answers to the session's request (SkillTrigger), handed to the session in the next cycle.
  void offerSkill(std::uint32_t request, std::shared_ptr<const teleop::SkillPlan> plan);
  void refuseSkill(std::uint32_t request);
  void cancelSkill();  // a request, a preview or a run: the instruments hold, the masters align
  // The session went back to Idle after running, or stopped on the emergency stop.
  bool ended() const { return ended_.load(std::memory_order_acquire); }

  // After stop(): the loop's own figures.
  PeriodSummary latency() const { return latency_.summary(); }
  PeriodSummary periods() const { return periods_.summary(); }
  std::uint64_t cycles() const { return cycles_; }
  std::uint64_t collisionBlockedCycles() const { return blocked_; }
  const io::Recording& run() const { return run_; }  // options.record_every_s
  // Each change of the activity annotation while operating, at the sample it applies to.
  const std::vector<std::pair<double, std::int32_t>>& runActivity() const { return run_activity_; }

 private:
  struct PedalSource {
    const hal::FootPedals* pedals;
    std::string name;
  };
  void serve();  // the thread
  void cycle(std::int64_t t0);
  teleop::ConsoleInput input(double t, std::int64_t& newest_stamp_ns);
  void readPedals(teleop::ConsoleInput& in);
  void publish(const teleop::TeleopOutput& out, const teleop::ConsoleInput& in);
  void record(const teleop::TeleopOutput& out, const teleop::ConsoleInput& in);
  void deliverSkillMail();

  struct SkillMail {
    bool pending = false, offer = false, cancel = false;
    std::uint32_t request = 0;
    std::shared_ptr<const teleop::SkillPlan> plan;
  };

  teleop::TeleopSession& session_;
  TeleopLink& link_;
  ControlUnit& unit_;
  ConsoleLoopOptions options_;
  std::vector<int> phantom_of_master_;  // unit PHANToM index per program connection
  std::array<std::vector<PedalSource>, teleop::kPedalRoles> pedal_sources_;
  std::array<std::uint64_t, teleop::kMaxMasters> last_frame_{};
  std::thread thread_;
  std::atomic<bool> stop_{false}, retract_{false}, estop_{false}, ended_{false};
  std::atomic<int> activity_{0}, feedback_{-1}, contacts_{-1};
  bool last_startstop_ = false, started_ = false;
  std::mutex skill_mutex_;
  SkillMail skill_mail_;
  mutable std::mutex snapshot_mutex_;
  ConsoleSnapshot snapshot_;
  PeriodHistogram latency_{std::chrono::microseconds(50000)};
  PeriodHistogram periods_{std::chrono::microseconds(50000)};
  std::uint64_t cycles_ = 0, blocked_ = 0;
  io::Recording run_;
  std::vector<std::pair<double, std::int32_t>> run_activity_;
  double next_row_s_ = 0.0;
};

}  // namespace aramis::control
