#pragma once
// The link settings of a set-up (the optional "links" object of the set-up file,
// docs/formats/setup.md): where each robot controller is and how fast its thread
// runs, the PHANToM rate, where the forwarded forces arrive and which CAN source
// the forwarder reads, and which simulators stand in for the hardware. The
// ControlUnit and the launchers (SimulatedSetUp, aramis-cli) read every address,
// port and rate from here; none is a constant in code.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "aramis/control/control_unit.hpp"
#include "aramis/model/json_reader.hpp"
#include "aramis/model/setup.hpp"

namespace aramis::control {

struct RobotLinkSettings {
  int track = 0;
  std::string controller = "127.0.0.1";  // IPv4 address of the controller (real hardware)
  std::uint16_t tcp_port = 10001;        // R3 data link
  std::uint16_t udp_port = 10000;        // MXT real-time link
  std::chrono::milliseconds reply_timeout{500};
  std::uint32_t max_consecutive_lost = 10;
};

struct ForceLinkSettings {
  bool measure = true;                     // start force acquisition with the unit
  std::string receive_host = "127.0.0.1";  // where the control computer receives the datagrams (formats.md 3.9)
  std::uint16_t udp_port = 0;              // 0: an ephemeral port, handed to the forwarder
  std::string can = "socketcan:can0";      // the forwarder's source on the second computer (hardware)
  std::filesystem::path amplifiers;        // amplifier file (CAN IDs, calibration); empty: the defaults of 3.9
  double rate_hz = 1220.0;                 // nominal frame rate per instrument
  ForceLinkOptions link;                   // silence limit, fade, thread period
};

struct SimulatorSettings {
  bool robots = true;     // one aramis-simrobot per track on ephemeral loopback ports (controller addresses unused)
  bool amplifier = true;  // aramis-simamp over a private seqpacket socket, aramis-forced forwarding over UDP
  std::string force_profile = "constant:0,0,0";  // aramis-simamp --profile
  std::vector<int> instruments{1, 2, 3};         // instruments the simulated amplifier sends for
};

struct LinkSettings {
  std::vector<RobotLinkSettings> robots;            // one per track of the set-up
  std::chrono::nanoseconds robot_thread_period{0};  // 0: from each controller's cycle (3 ms for 7.11 ms)
  std::chrono::nanoseconds phantom_period{1000000};
  ForceLinkSettings force;
  SimulatorSettings simulators;

  const RobotLinkSettings& robot(int track) const;  // throws ConfigError for a track without settings
  // The unit's loop options from these settings (rates and periods); the rest as `base`.
  ControlUnitOptions unitOptions(ControlUnitOptions base = {}) const;

  // The set-up's "links" object; every key optional, unknown keys refused (ConfigError naming file and key).
  // A set-up made in code (no file) gets the defaults.
  static LinkSettings load(const SetUp& setup);
  static LinkSettings parse(const JsonReader& links, const SetUp& setup);
};

}  // namespace aramis::control
