#pragma once
// A simulated MELFA controller (docs/hal.md "The simulator", docs/protocols/melfa.md): the R3 data
// link over TCP and the MXT real-time protocol over UDP, a kinematic joint model
// with the joint and speed limits of the robot description, servo state, the
// controller program and its Mxt mode, and its own interpolation cycle. Run by
// aramis-simrobot as a separate process; fault injection for tests.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "aramis/model/robot_description.hpp"

namespace aramis::sim {

struct SimFaults {
  double drop_pct = 0.0;       // replies not sent
  double delay_ms = 0.0;       // every reply sent this much later
  double duplicate_pct = 0.0;  // replies sent twice
  double reorder_pct = 0.0;    // replies held back and sent after the next one
  double garbage_pct = 0.0;    // replies replaced by a datagram of random bytes and length
  double foreign_pct = 0.0;    // a copy of the reply also sent from another UDP port (a foreign source)
  double silent_after_s = -1;  // stop answering (UDP and TCP) this long after the first UDP packet; < 0: never
  std::uint64_t seed = 1;
};

struct SimRobotOptions {
  std::string bind = "127.0.0.1";
  std::uint16_t tcp_port = 10001;  // 0: any free port
  std::uint16_t udp_port = 10000;
  double cycle_ms = 0.0;                      // 0: the robot description's controller cycle
  double servo_on_delay_ms = 50;              // SRVON takes effect this much later (brakes released)
  std::optional<kinematics::Joints> initial;  // joints at start; default: the robot description's home
  SimFaults faults;
};

// Error numbers the simulator raises (docs/protocols/melfa.md).
inline constexpr int kErrorJointLimit = 7020;
inline constexpr int kErrorSpeedLimit = 7010;
inline constexpr int kErrorBadPacket = 7030;
inline constexpr int kErrorNeedsOperationRight = 3100;
inline constexpr int kErrorServoOff = 3200;
inline constexpr int kErrorNoProgram = 3300;
inline constexpr int kErrorUnknownCommand = 1000;
inline constexpr int kErrorBadArgument = 1010;
inline constexpr int kErrorActive = 1020;

class SimRobot {
 public:
  SimRobot(model::RobotDescription robot, SimRobotOptions options);  // binds the sockets; throws std::runtime_error
  ~SimRobot();
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  std::uint16_t tcpPort() const;
  std::uint16_t udpPort() const;
  // Serves until `stop` is set (checked at least once per controller cycle). Events go to stderr.
  void run(const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aramis::sim
