#include "aramis/teleop/tremor_canceller.hpp"

#include "aramis/kinematics/frame.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace aramis::teleop {

namespace {

constexpr double kTwoPi = 2.0 * kinematics::kPi;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("tremor filter: " + what);
}

// Phase wrap keeps sin/cos arguments small over long sessions.
double wrap(double phase) { return phase >= kTwoPi ? phase - kTwoPi : phase; }

// The cascade of identical sections: H(e^{j omega})^n.
std::complex<double> highPassResponse(const BiquadCoefficients& section, double omega) {
  return std::pow(section.response(omega), static_cast<int>(TremorCanceller::kHighPassSections));
}

}  // namespace

void validate(const TremorFilterParams& p, double rate_hz) {
  require(rate_hz > 0.0, "sampling rate must be positive");
  require(p.harmonics >= 1 && p.harmonics <= TremorCanceller::kMaxHarmonics, "harmonics must be 1..4");
  require(p.highpass_hz > 0.0 && p.highpass_hz < p.band_min_hz, "highpass_hz must lie in (0, band_min_hz)");
  require(p.band_min_hz < p.band_max_hz, "band_min_hz must be below band_max_hz");
  require(p.band_max_hz * p.harmonics < 0.5 * rate_hz,
          "band_max_hz * harmonics must stay below half the sampling rate (" + std::to_string(rate_hz) + " Hz)");
  require(p.initial_hz >= p.band_min_hz && p.initial_hz <= p.band_max_hz, "initial_hz must lie in the band");
  require(p.amplitude_time_constant_s > 0.0 && p.frequency_time_constant_s > 0.0, "time constants must be positive");
  require(p.amplitude_floor_mm > 0.0, "amplitude_floor_mm must be positive");
}

TremorCanceller::TremorCanceller(const TremorFilterParams& params, double rate_hz)
    : params_(params), rate_hz_(rate_hz) {
  validate(params, rate_hz);
  highpass_.fill(Biquad(butterworthHighPass(params.highpass_hz, rate_hz)));
  // LMS on a unit sinusoid reference (power 1/2): the weight error decays as (1 - mu)^k, so
  // mu = 1 / (tau * rate) gives the time constant tau in seconds at any sampling rate.
  mu_weights_ = 1.0 / (params.amplitude_time_constant_s * rate_hz);
  mu_frequency_ = 1.0 / (params.frequency_time_constant_s * rate_hz);
  omega_ = kTwoPi * params.initial_hz / rate_hz;
  omega_min_ = kTwoPi * params.band_min_hz / rate_hz;
  omega_max_ = kTwoPi * params.band_max_hz / rate_hz;
}

double TremorCanceller::tremorInHighPass(double phase) const {
  double s = 0.0;
  for (int r = 0; r < params_.harmonics; ++r) {
    const double a = (r + 1) * phase;
    s += w_sin_[r] * std::sin(a) + w_cos_[r] * std::cos(a);
  }
  return s;
}

double TremorCanceller::tremorInRawSignal(double phase) const {
  double s = 0.0;
  const BiquadCoefficients& hp = highpass_[0].coefficients();
  for (int r = 0; r < params_.harmonics; ++r) {
    const std::complex<double> h = highPassResponse(hp, (r + 1) * omega_);
    const double a = (r + 1) * phase - std::arg(h);
    s += (w_sin_[r] * std::sin(a) + w_cos_[r] * std::cos(a)) / std::abs(h);
  }
  return s;
}

void TremorCanceller::adapt(double error, double phase) {
  for (int r = 0; r < params_.harmonics; ++r) {
    const double a = (r + 1) * phase;
    w_sin_[r] += 2.0 * mu_weights_ * error * std::sin(a);
    w_cos_[r] += 2.0 * mu_weights_ * error * std::cos(a);
  }
  // Frequency: the fitted fundamental is A sin(phase + psi) with psi = atan2(w_cos, w_sin); when the
  // model frequency is off by d rad/sample the weights rotate, psi growing by d per sample. Feeding
  // a fraction of that rotation back into omega is a frequency-locked loop whose speed depends
  // neither on the tremor amplitude nor on the sampling rate. Below the amplitude floor the phase
  // of the weights is noise, and the frequency is held.
  const double psi = std::atan2(w_cos_[0], w_sin_[0]);
  if (std::hypot(w_sin_[0], w_cos_[0]) > params_.amplitude_floor_mm) {
    double rotation = psi - last_psi_;
    if (rotation > kinematics::kPi) rotation -= kTwoPi;
    if (rotation < -kinematics::kPi) rotation += kTwoPi;
    omega_ = std::clamp(omega_ + mu_frequency_ * rotation, omega_min_, omega_max_);
  }
  last_psi_ = psi;
  unlockFromSubharmonic();
}

// With harmonics, omega can lock onto a sub-harmonic of the tremor (6 Hz for a 12 Hz tremor, the
// fitted "fundamental" then empty and the tremor carried by the second term). When a harmonic
// clearly dominates the fundamental, omega moves up to it and the weights follow.
void TremorCanceller::unlockFromSubharmonic() {
  const double fundamental = std::hypot(w_sin_[0], w_cos_[0]);
  for (int r = 1; r < params_.harmonics; ++r) {
    const double a = std::hypot(w_sin_[r], w_cos_[r]);
    const double omega = (r + 1) * omega_;
    if (a < params_.amplitude_floor_mm || a < 2.0 * fundamental || omega > omega_max_) continue;
    omega_ = omega;
    phase_ = std::fmod((r + 1) * phase_, kTwoPi);
    w_sin_[0] = w_sin_[r];
    w_cos_[0] = w_cos_[r];
    for (int k = 1; k < params_.harmonics; ++k) w_sin_[k] = w_cos_[k] = 0.0;
    last_psi_ = std::atan2(w_cos_[0], w_sin_[0]);
    return;
  }
}

double TremorCanceller::step(double x) {
  double y = x;
  for (Biquad& section : highpass_) y = section.step(y);
  const double phase = phase_;
  estimate_ = tremorInRawSignal(phase);
  adapt(y - tremorInHighPass(phase), phase);
  phase_ = wrap(phase_ + omega_);
  return x - estimate_;
}

void TremorCanceller::settle(double x) {
  highpass_[0].settle(x);
  for (std::size_t i = 1; i < highpass_.size(); ++i) highpass_[i].settle(0.0);  // a high-pass passes no constant
}

double TremorCanceller::frequencyHz() const { return omega_ * rate_hz_ / kTwoPi; }

double TremorCanceller::amplitude() const {
  return std::hypot(w_sin_[0], w_cos_[0]) / std::abs(highPassResponse(highpass_[0].coefficients(), omega_));
}

TremorCanceller3::TremorCanceller3(const TremorFilterParams& params, double rate_hz)
    : enabled_(params.enabled),
      axes_{TremorCanceller(params, rate_hz), TremorCanceller(params, rate_hz), TremorCanceller(params, rate_hz)} {}

kinematics::Vector3 TremorCanceller3::step(const kinematics::Vector3& x) {
  if (!enabled_) return x;
  return {axes_[0].step(x.x()), axes_[1].step(x.y()), axes_[2].step(x.z())};
}

void TremorCanceller3::settle(const kinematics::Vector3& x) {
  for (int i = 0; i < 3; ++i) axes_[static_cast<std::size_t>(i)].settle(x[i]);
}

}  // namespace aramis::teleop
