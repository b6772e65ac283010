#pragma once
// Force acquisition (thesis 2.6, 3.3.5, 3.4.1): calibrated forces per instrument
// in the gauge frame G, as forwarded by aramis-forced (docs/protocols/force.md).
#include <cstdint>
#include <optional>

#include "aramis/kinematics/frame.hpp"

namespace aramis::hal {

struct ForceReading {
  int instrument = 0;                                         // 1..3
  kinematics::Vector3 force_N = kinematics::Vector3::Zero();  // gauge frame G
  double t_s = 0.0;                                           // sender clock
  std::uint32_t seq = 0;                                      // datagram sequence number
};

class ForceSensor {
 public:
  virtual ~ForceSensor() = default;
  ForceSensor() = default;
  ForceSensor(const ForceSensor&) = delete;
  ForceSensor& operator=(const ForceSensor&) = delete;

  // The newest reading of an instrument, if one arrived within the staleness limit.
  virtual std::optional<ForceReading> latest(int instrument) = 0;
  // The offset-reset pedal (3.3.5): the current readings become the zero.
  virtual void resetOffsets() = 0;
  // Takes in whatever arrived (non-blocking), for a sensor read by the ControlUnit's force-acquisition thread
  // rather than by a thread of its own; returns how many messages were taken.
  virtual int poll() { return 0; }
};

}  // namespace aramis::hal
