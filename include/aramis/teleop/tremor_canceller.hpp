#pragma once
// Physiological-tremor cancellation for the master console (thesis
// 3.4.1, docs/teleop.md "Tremor cancellation"). A plain low-pass cannot remove an 8-12 Hz tremor without delaying the
// intended motion; an adaptive canceller can, because it subtracts a model of
// the tremor instead of smoothing the signal.
//
// Per axis, in the manner of the weighted-frequency Fourier linear combiner
// (WFLC) of handheld micro-surgery instruments:
//   1. y = HP(x): three cascaded 2nd-order Butterworth high-pass sections (default
//      5 Hz) remove the voluntary motion from what the adaptive part sees.
//   2. A Fourier linear combiner (LMS weights of sin and cos of each harmonic of a
//      phase that advances by omega per sample) fits the tremor in y, and omega
//      tracks the tremor frequency within a band: where WFLC takes a gradient step
//      on omega (whose speed depends on the tremor amplitude and which can run off
//      while the weights are still small), here omega follows the rotation of the
//      fitted phasor, a frequency-locked loop.
//   3. The fitted tremor is carried back from the high-passed domain to the raw
//      signal exactly: at the tracked frequency the high-pass has the complex gain
//      H(e^{j r omega}), so each harmonic is rotated by -arg H and scaled by 1/|H|.
//   4. Output = x - tremor estimate. The voluntary motion never passes through a
//      filter on its way to the output, so it is not delayed.
// All time constants are in seconds and frequencies in Hz, so the behaviour does
// not depend on the sampling rate. No allocation after construction.
#include <array>
#include <vector>

#include "aramis/kinematics/frame.hpp"
#include "aramis/teleop/biquad.hpp"

namespace aramis::teleop {

struct TremorFilterParams {
  bool enabled = true;
  double highpass_hz = 5.0;  // separates tremor from voluntary motion
  double band_min_hz = 6.0;  // frequency tracking range of the WFLC
  double band_max_hz = 16.0;
  double initial_hz = 10.0;                // start of frequency tracking
  int harmonics = 2;                       // Fourier terms (1..4)
  double amplitude_time_constant_s = 0.1;  // adaptation of the Fourier weights
  double frequency_time_constant_s = 0.1;  // adaptation of the frequency
  double amplitude_floor_mm = 0.02;        // normalisation floor of the frequency update
};

// Throws std::invalid_argument naming the parameter when it is out of range for `rate_hz`.
void validate(const TremorFilterParams& p, double rate_hz);

class TremorCanceller {
 public:
  static constexpr int kMaxHarmonics = 4;
  static constexpr std::size_t kHighPassSections = 3;
  TremorCanceller(const TremorFilterParams& params, double rate_hz);

  // One sample in, the tremor-free sample out.
  double step(double x);
  // Start from a resting input x (no start-up transient of the high-pass).
  void settle(double x);

  double frequencyHz() const;  // tracked tremor frequency
  double amplitude() const;    // amplitude of the fitted fundamental (input units)
  double lastEstimate() const { return estimate_; }

 private:
  double tremorInHighPass(double phase) const;
  double tremorInRawSignal(double phase) const;
  void adapt(double error, double phase);
  void unlockFromSubharmonic();

  TremorFilterParams params_;
  double rate_hz_;
  std::array<Biquad, kHighPassSections> highpass_;
  double mu_weights_, mu_frequency_;
  double omega_, omega_min_, omega_max_;  // rad/sample
  double phase_ = 0.0;
  double last_psi_ = 0.0;
  std::array<double, kMaxHarmonics> w_sin_{}, w_cos_{};
  double estimate_ = 0.0;
};

// Three independent axes for a position (mm).
class TremorCanceller3 {
 public:
  TremorCanceller3(const TremorFilterParams& params, double rate_hz);
  kinematics::Vector3 step(const kinematics::Vector3& x);
  void settle(const kinematics::Vector3& x);
  bool enabled() const { return enabled_; }

 private:
  bool enabled_;
  std::array<TremorCanceller, 3> axes_;
};

}  // namespace aramis::teleop
