#pragma once
// The default simulated set-up on any machine: one aramis-simrobot process per
// track of a set-up (free loopback ports), a Mitsubishi6SL link connected to
// each with its servos on, attached to a ControlUnit. Used by aramis-cli
// rt-bench and teleop and by the GUI.
#include <chrono>
#include <map>
#include <memory>
#include <vector>

#include "aramis/control/control_unit.hpp"
#include "aramis/sim/sim_robot_process.hpp"

namespace aramis::control {

struct SimulatedRobotsOptions {
  std::uint32_t max_consecutive_lost = 10;
  std::chrono::milliseconds reply_timeout{500};
  std::map<int, kin::Joints> initial;  // per track; default the set-up's home posture
};

class SimulatedRobots {
 public:
  // Throws hal::LinkError (a link would not come up) or std::runtime_error (a simulator would not start).
  SimulatedRobots(ControlUnit& unit, const SimulatedRobotsOptions& options = {});
  ~SimulatedRobots();
  SimulatedRobots(const SimulatedRobots&) = delete;
  SimulatedRobots& operator=(const SimulatedRobots&) = delete;

  // After unit.start(): waits until every robot thread streams; throws std::runtime_error after `timeout`.
  void waitStreaming(std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) const;

  // After unit.stop() or a halt: servos off on every link (errors ignored: the link may be gone).
  void servosOff();

 private:
  ControlUnit& unit_;
  std::vector<std::unique_ptr<sim::SimRobotProcess>> processes_;
};

}  // namespace aramis::control
