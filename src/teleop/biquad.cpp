#include "aramis/teleop/biquad.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace aramis::teleop {

namespace {

// Prewarped analog corner K = tan(pi fc / fs) and the common denominator of the order-2 Butterworth.
struct Prewarp {
  double k = 0.0, norm = 0.0;
};

Prewarp prewarp(double corner_hz, double rate_hz) {
  if (!(corner_hz > 0.0) || !(rate_hz > 0.0) || !(corner_hz < 0.5 * rate_hz))
    throw std::invalid_argument("Butterworth corner " + std::to_string(corner_hz) + " Hz must lie in (0, " +
                                std::to_string(0.5 * rate_hz) + ") Hz at " + std::to_string(rate_hz) + " Hz");
  const double k = std::tan(std::numbers::pi * corner_hz / rate_hz);
  return {k, 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k)};
}

BiquadCoefficients denominator(const Prewarp& p) {
  BiquadCoefficients c;
  c.a1 = 2.0 * (p.k * p.k - 1.0) * p.norm;
  c.a2 = (1.0 - std::numbers::sqrt2 * p.k + p.k * p.k) * p.norm;
  return c;
}

}  // namespace

std::complex<double> BiquadCoefficients::response(double omega) const {
  const std::complex<double> z1 = std::polar(1.0, -omega);
  const std::complex<double> z2 = z1 * z1;
  return (b0 + b1 * z1 + b2 * z2) / (1.0 + a1 * z1 + a2 * z2);
}

BiquadCoefficients butterworthLowPass(double corner_hz, double rate_hz) {
  const Prewarp p = prewarp(corner_hz, rate_hz);
  BiquadCoefficients c = denominator(p);
  c.b0 = p.k * p.k * p.norm;
  c.b1 = 2.0 * c.b0;
  c.b2 = c.b0;
  return c;
}

BiquadCoefficients butterworthHighPass(double corner_hz, double rate_hz) {
  const Prewarp p = prewarp(corner_hz, rate_hz);
  BiquadCoefficients c = denominator(p);
  c.b0 = p.norm;
  c.b1 = -2.0 * p.norm;
  c.b2 = p.norm;
  return c;
}

void Biquad::settle(double x) {
  // Steady state of a constant input: y = H(1) x; solve the state equations for z1, z2.
  const double gain = (c_.b0 + c_.b1 + c_.b2) / (1.0 + c_.a1 + c_.a2);
  const double y = gain * x;
  z2_ = c_.b2 * x - c_.a2 * y;
  z1_ = c_.b1 * x - c_.a1 * y + z2_;
}

}  // namespace aramis::teleop
