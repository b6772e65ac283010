#pragma once
// Robot (thesis 3.5, fig. 3.28): the joint-space interface every manipulator
// back end implements, real link or simulator. Joint values are the controller's
// joint angles q in radians (docs/kinematics.md); nothing here knows Cartesian
// space, trocars or views. Implementations: Mitsubishi6SL (R3 data link over TCP,
// MXT real-time UDP), KukaKR6 (serial link to the controller-side server).
//
// Threading: the ControlUnit's robot thread is the only caller of every method
// except description(); no method may block longer than the link's reply timeout.
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "aramis/kinematics/dh_chain.hpp"
#include "aramis/model/robot_description.hpp"

namespace aramis::hal {

// What a link knows of itself; a fault is sticky until the next connect().
enum class LinkState {
  Disconnected,
  Connected,  // data link open, not streaming
  RealTime,   // streaming joints every controller cycle
  Fault,      // the link failed; the robot was brought to the safe state
};

const char* toString(LinkState s);

// The outcome of one real-time tick (one call per robot-thread period).
struct CycleResult {
  bool sent = false;                                         // a command packet went out in this tick
  bool reply = false;                                        // a controller reply arrived in this tick
  kinematics::Joints measured = kinematics::Joints::Zero();  // latest joints the controller reported
  std::uint64_t controller_cycle = 0;                        // the controller's cycle counter of `measured`
  std::uint32_t lost = 0;                                    // replies the link counts as lost so far
  std::uint32_t late = 0;                                    // controller cycles without a command so far
  std::uint64_t idle = 0;  // controller cycles without a command so far as the controller reports them (MELFA
                           // TCount of the replies; 0 where the controller does not tell)
};

// Any failure of a link: names the robot, the operation and the cause. After it
// the link is in LinkState::Fault and safeStop() has been attempted.
class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Robot {
 public:
  virtual ~Robot() = default;
  Robot() = default;
  Robot(const Robot&) = delete;
  Robot& operator=(const Robot&) = delete;

  // The robot type: DH chain, joint limits (position and speed), home posture, controller cycle.
  virtual const model::RobotDescription& description() const = 0;
  virtual LinkState state() const = 0;
  virtual std::string lastFault() const = 0;

  virtual void connect() = 0;              // opens the data link; throws LinkError
  virtual void disconnect() noexcept = 0;  // ends real-time mode and servos off first where needed
  virtual void servosOn() = 0;             // throws LinkError
  virtual void servosOff() = 0;
  virtual bool servosAreOn() = 0;
  virtual kinematics::Joints readJoints() = 0;  // over the data link (not in real-time mode)

  // Real-time mode: startRealTime() prepares the controller (program, first packet);
  // tick() is called every robot-thread period with the joints to command (already
  // limited and collision-gated by the caller; the link re-checks the joint and
  // speed limits and refuses to send a violating command with LinkError).
  virtual void startRealTime() = 0;
  virtual CycleResult tick(const kinematics::Joints& command) = 0;
  virtual void stopRealTime() noexcept = 0;

  // Real-time mode: the controller cycle in which the command of the next tick() will be used, on the counter of
  // CycleResult::controller_cycle (docs/control.md "Set-points on the controller's clock"). MELFA: the CCount the
  // next MOVE packet carries (one packet per controller cycle, docs/protocols/melfa.md); Kuka: the server poll that
  // will take the next POS (docs/protocols/kuka.md). A trajectory sampled at this cycle times controllerCycle()
  // moves the same distance in every controller cycle whatever the phase of the robot thread. May read what the
  // controller sent so far (never blocks); throws LinkError like tick().
  virtual std::uint64_t commandCycle() = 0;

  // The safe state on any fault or emergency stop: end real-time mode (END packet),
  // servos off. Never throws, never blocks longer than the reply timeout.
  virtual void safeStop() noexcept = 0;

  // The controller's interpolation cycle (7.11 ms CRn-500/CR750, 3.5 ms CR800, 20 ms Kuka server).
  virtual std::chrono::nanoseconds controllerCycle() const = 0;
};

}  // namespace aramis::hal
