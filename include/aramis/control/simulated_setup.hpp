#pragma once
// The whole simulated set-up on any machine (docs/control.md): every simulator the
// set-up's link settings name, started and wired to a ControlUnit, so that the
// application runs complete without hardware. A plain C++ API (no Qt) for the GUI,
// aramis-cli teleop and rt-bench:
//   - one aramis-simrobot per track, each behind a Mitsubishi6SL link attached to the
//     unit (SimulatedRobots), when "simulators.robots";
//   - the simulated amplifier aramis-simamp feeding CAN frames over a private Unix
//     SOCK_SEQPACKET socket (the seqpacket: source, since SocketCAN vcan needs
//     privileges), aramis-forced reading it and forwarding calibrated forces over UDP
//     to a UdpForceSensor attached to the unit's force-acquisition thread, when
//     "force.measure" and "simulators.amplifier".
// Every child process is ended and reaped by the destructor (after the unit's loops
// stopped) and on every failure path of the constructor; each also gets SIGTERM
// should the thread that made the SimulatedSetUp end first (PR_SET_PDEATHSIG), so
// none outlives a crash. Children's stderr goes to `log_dir` when given.
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "aramis/control/control_unit.hpp"
#include "aramis/control/link_settings.hpp"
#include "aramis/control/simulated_robots.hpp"

namespace aramis::control {

class ChildProcess;

struct SimulatedSetUpOptions {
  std::map<int, kin::Joints> initial;  // per track; default the set-up's home posture
  bool robots = true;                  // false: leave the robots out even if the settings simulate them
  bool forces = true;                  // false: leave force acquisition out
  std::string force_profile;           // overrides simulators.force_profile when not empty
  std::filesystem::path log_dir;       // where the children's stderr goes (empty: inherited)
};

class SimulatedSetUp {
 public:
  // Throws std::runtime_error (a simulator would not start) or hal::LinkError (a link would not come up);
  // whatever was started is ended before the exception leaves.
  SimulatedSetUp(ControlUnit& unit, const LinkSettings& settings, const SimulatedSetUpOptions& options = {});
  ~SimulatedSetUp();  // unit.stop(), servos off, every child ended and reaped
  SimulatedSetUp(const SimulatedSetUp&) = delete;
  SimulatedSetUp& operator=(const SimulatedSetUp&) = delete;

  // After unit.start(): every robot thread streams and (with forces) every simulated instrument's force arrived;
  // throws std::runtime_error after `timeout`.
  void waitReady(std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) const;
  // After unit.stop() or a halt: servos off on every link.
  void servosOff();

  bool forces() const { return forwarder_ != nullptr; }
  std::uint16_t forcePort() const { return force_port_; }
  // Process ids of the helper processes still running (tests: none survives the destructor).
  std::vector<pid_t> helperPids() const;

 private:
  void startForces(const LinkSettings& settings, const SimulatedSetUpOptions& options);
  void endHelpers() noexcept;

  ControlUnit& unit_;
  std::unique_ptr<SimulatedRobots> robots_;
  std::filesystem::path dir_;  // private directory of the amplifier socket
  std::unique_ptr<ChildProcess> amplifier_, forwarder_;
  std::vector<int> instruments_;
  std::uint16_t force_port_ = 0;
};

}  // namespace aramis::control
