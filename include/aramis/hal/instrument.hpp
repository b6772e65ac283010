#pragma once
// Instrument (thesis 3.5, 2.3): the servo joints of an EndoWrist-like instrument
// driven by the instrument's motor unit: shaft rotation, wrist, and the two
// fingers (jaw halves). Radians; ranges from the instrument description.
#include "aramis/model/instrument_description.hpp"

namespace aramis::hal {

struct InstrumentJoints {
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

  virtual const InstrumentDescription& description() const = 0;
  // Commands the servo joints (clamped to the description's ranges); throws hal::LinkError on a link failure.
  virtual void write(const InstrumentJoints& q) = 0;
  virtual InstrumentJoints read() = 0;
  // Opening of the jaws, 0 closed .. 1 fully open, derived from the fingers.
  virtual double gripOpening() = 0;
};

}  // namespace aramis::hal
