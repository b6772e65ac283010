#pragma once
// A simulated EndoWrist-like instrument (thesis 2.3, 3.3.1): the motor unit's servos as
// rate-limited joints. write() clamps each command to the description's range and sets
// it as the target; each joint moves towards its target at no more than its maximum
// speed (a pure rate limit, no overshoot), evaluated lazily at read() from the clock.
// Joint mapping onto the description (docs/formats/instrument.md):
//   shaft_roll -> "roll", wrist -> "pitch", finger1 and finger2 -> "yaw" (each jaw half).
// gripOpening() = clamp((finger1 - finger2) / (yaw.max - yaw.min), 0, 1).
// An instrument without a wrist (endoscope) keeps wrist and fingers at 0.
// Threading: one thread calls write/read/gripOpening.
#include <functional>

#include "aramis/hal/instrument.hpp"

namespace aramis::hal {

class SimulatedInstrument final : public Instrument {
 public:
  // `clock` returns seconds (default: CLOCK_MONOTONIC); tests pass their own.
  explicit SimulatedInstrument(model::InstrumentDescription description, std::function<double()> clock = {});

  const model::InstrumentDescription& description() const override { return description_; }
  void write(const InstrumentServos& q) override;
  InstrumentServos read() override;
  double gripOpening() override;
  InstrumentServos target() const { return target_; }

 private:
  void advance();
  InstrumentServos clamp(const InstrumentServos& q) const;
  model::InstrumentDescription description_;
  std::function<double()> clock_;
  InstrumentServos current_{}, target_{};
  double last_t_ = 0.0;
};

}  // namespace aramis::hal
