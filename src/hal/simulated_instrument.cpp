#include "aramis/hal/simulated_instrument.hpp"

#include <algorithm>
#include <cmath>

#include "aramis/hal/posix_io.hpp"

namespace aramis::hal {

namespace {
double toward(double from, double to, double max_step) { return from + std::clamp(to - from, -max_step, max_step); }
double within(double v, const kinematics::JointLimits& l) {
  return std::isfinite(v) ? std::clamp(v, l.min_rad, l.max_rad) : 0.0;
}
}  // namespace

SimulatedInstrument::SimulatedInstrument(model::InstrumentDescription description, std::function<double()> clock)
    : description_(std::move(description)),
      clock_(clock ? std::move(clock) : std::function<double()>(monotonicSeconds)) {
  current_ = target_ = clamp({});
  last_t_ = clock_();
}

InstrumentServos SimulatedInstrument::clamp(const InstrumentServos& q) const {
  const kinematics::InstrumentGeometry& g = description_.geometry;
  InstrumentServos out;
  out.shaft_roll_rad = within(q.shaft_roll_rad, g.roll);
  if (description_.has_wrist) {
    out.wrist_rad = within(q.wrist_rad, g.pitch);
    out.finger1_rad = within(q.finger1_rad, g.yaw);
    out.finger2_rad = within(q.finger2_rad, g.yaw);
  }
  return out;
}

void SimulatedInstrument::advance() {
  const double now = clock_();
  const double dt = std::max(0.0, now - last_t_);
  last_t_ = now;
  const kinematics::InstrumentGeometry& g = description_.geometry;
  current_.shaft_roll_rad = toward(current_.shaft_roll_rad, target_.shaft_roll_rad, g.roll.max_speed_rad_s * dt);
  current_.wrist_rad = toward(current_.wrist_rad, target_.wrist_rad, g.pitch.max_speed_rad_s * dt);
  current_.finger1_rad = toward(current_.finger1_rad, target_.finger1_rad, g.yaw.max_speed_rad_s * dt);
  current_.finger2_rad = toward(current_.finger2_rad, target_.finger2_rad, g.yaw.max_speed_rad_s * dt);
}

void SimulatedInstrument::write(const InstrumentServos& q) {
  advance();
  target_ = clamp(q);
}

InstrumentServos SimulatedInstrument::read() {
  advance();
  return current_;
}

double SimulatedInstrument::gripOpening() {
  const InstrumentServos q = read();
  const kinematics::JointLimits& yaw = description_.geometry.yaw;
  const double span = yaw.max_rad - yaw.min_rad;
  return span > 0 ? std::clamp((q.finger1_rad - q.finger2_rad) / span, 0.0, 1.0) : 0.0;
}

}  // namespace aramis::hal
