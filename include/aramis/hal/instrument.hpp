#pragma once
// Instrument (thesis 3.5, 2.3): the servo joints of an EndoWrist-like instrument
// driven by the instrument's motor unit: shaft rotation, wrist, and the two
// fingers (jaw halves). Radians; ranges from the instrument description.
#include "aramis/model/instrument_description.hpp"

namespace aramis::hal {

struct InstrumentServos {
  double shaft_roll_rad = 0.0;
  double wrist_rad = 0.0;
  double finger1_rad = 0.0;
  double finger2_rad = 0.0;
};

class Instrument {
 public:
  virtual ~Instrument() = default;
  Instrument() = default;
  Instrument(const Instrument&) = delete;
  Instrument& operator=(const Instrument&) = delete;

  virtual const model::InstrumentDescription& description() const = 0;
  // Commands the servo joints (clamped to the description's ranges); throws hal::LinkError on a link failure.
  virtual void write(const InstrumentServos& q) = 0;
  virtual InstrumentServos read() = 0;
  // Opening of the jaws, 0 closed .. 1 fully open, derived from the fingers.
  virtual double gripOpening() = 0;
};

// The arm model's instrument joints (kinematics/trocar.hpp, the collision model) from the servo joints, as
// hal/simulated_instrument.hpp maps them onto the description: shaft roll -> roll, wrist -> pitch, the mean of the
// two fingers -> yaw (docs/formats/instrument.md).
inline kinematics::InstrumentJoints armJoints(const InstrumentServos& servo) {
  kinematics::InstrumentJoints j;
  j.roll_rad = servo.shaft_roll_rad;
  j.pitch_rad = servo.wrist_rad;
  j.yaw_rad = 0.5 * (servo.finger1_rad + servo.finger2_rad);
  return j;
}

// The servo joints for arm-model joints with the jaws opened by half_opening_rad on each side of the yaw.
inline InstrumentServos servoJoints(const kinematics::InstrumentJoints& arm, double half_opening_rad) {
  return {arm.roll_rad, arm.pitch_rad, arm.yaw_rad + half_opening_rad, arm.yaw_rad - half_opening_rad};
}

}  // namespace aramis::hal
