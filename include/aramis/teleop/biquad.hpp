#pragma once
// Second-order IIR sections (direct form II transposed) with the Butterworth
// designs by the bilinear transform, and the exact frequency response of the
// digital filter (needed to undo its phase at the tremor frequency).
#include <complex>

namespace aramis::teleop {

struct BiquadCoefficients {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;  // numerator
  double a1 = 0.0, a2 = 0.0;            // denominator (a0 = 1)

  // H(e^{j omega}) for omega in rad/sample.
  std::complex<double> response(double omega_rad_per_sample) const;
};

// Butterworth low- and high-pass of order 2, corner `corner_hz` at sampling rate `rate_hz`
// (prewarped bilinear transform). Throws std::invalid_argument unless 0 < corner < rate/2.
BiquadCoefficients butterworthLowPass(double corner_hz, double rate_hz);
BiquadCoefficients butterworthHighPass(double corner_hz, double rate_hz);

class Biquad {
 public:
  Biquad() = default;
  explicit Biquad(const BiquadCoefficients& c) : c_(c) {}
  double step(double x) {
    const double y = c_.b0 * x + z1_;
    z1_ = c_.b1 * x - c_.a1 * y + z2_;
    z2_ = c_.b2 * x - c_.a2 * y;
    return y;
  }
  // Starts from the steady state of a constant input x (no start-up transient).
  void settle(double x);
  void reset() { z1_ = z2_ = 0.0; }
  const BiquadCoefficients& coefficients() const { return c_; }

 private:
  BiquadCoefficients c_;
  double z1_ = 0.0, z2_ = 0.0;
};

}  // namespace aramis::teleop
