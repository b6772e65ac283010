#pragma once
// The simulated strain-gauge amplifier (aramis-simamp, docs/protocols/force.md):
// scripted force profiles and the encoding of measurement frames exactly as the
// amplifiers send them (docs/protocols/force.md).
#include <linux/can.h>

#include <array>
#include <string>

#include "aramis/hal/force_amplifier.hpp"

namespace aramis::sim {

// A force over time per instrument, from a profile spec:
//   constant:FX,FY,FZ        the same force always (N)
//   sine:AMP,HZ              fx = AMP sin(w t + p), fy = AMP cos(w t + p), fz = AMP/2 sin(2 w t + p),
//                            w = 2 pi HZ, phase p = instrument * pi / 4
//   step:T,FX,FY,FZ          zero before T seconds, the force from T on
class ForceProfile {
 public:
  // Throws std::invalid_argument naming the spec and what is wrong.
  static ForceProfile parse(const std::string& spec);
  std::array<double, 3> at(double t_s, int instrument) const;
  const std::string& spec() const { return spec_; }

 private:
  enum class Kind : std::uint8_t { Constant, Sine, Step };
  Kind kind_ = Kind::Constant;
  std::array<double, 4> p_{0, 0, 0, 0};
  std::string spec_;
};

// raw = round(f / full_scale * 32768) + 32768, saturated to 0..65535 (the inverse of the decoder's scale).
std::uint16_t rawFromForce(double force_n, double full_scale_n);
// A measurement frame of one instrument: ID, DLC 8, x, y, z, spare (32768) big-endian.
can_frame measurementFrame(const hal::AmplifierChannelSet& set, const std::array<double, 3>& force_n);

}  // namespace aramis::sim
