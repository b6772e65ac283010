#include "aramis/trajectory/sigmoid_ramp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aramis::trajectory {

namespace {

double logistic(double z) { return 1.0 / (1.0 + std::exp(-z)); }
// log(1 + e^z) without overflow.
double softplus(double z) { return z > 0.0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z)); }

}  // namespace

SigmoidRamp::SigmoidRamp(double duration_s, double ramp_in_s, double ramp_out_s, double n)
    : duration_(duration_s), ramp_in_(ramp_in_s), ramp_out_(ramp_out_s), n_(n) {
  if (!(duration_s > 0.0) || !(ramp_in_s >= 0.0) || !(ramp_out_s >= 0.0) ||
      !(ramp_in_s + ramp_out_s <= duration_s * (1.0 + 1e-12)) || !(n > 0.0))
    throw std::invalid_argument("SigmoidRamp: needs T > 0, ramps >= 0 with t_a + t_d <= T, n > 0");
  c_ = duration_ / (duration_ - 0.5 * ramp_in_ - 0.5 * ramp_out_);
}

double SigmoidRamp::profile(double x, double n) {
  const double lo = logistic(-n), hi = logistic(n);
  return (logistic(n * (2.0 * x - 1.0)) - lo) / (hi - lo);
}

double SigmoidRamp::profileIntegral(double x, double n) {
  const double lo = logistic(-n), hi = logistic(n);
  // integral of s(n(2x-1)) dx = softplus(n(2x-1)) / (2n)
  const double raw = (softplus(n * (2.0 * x - 1.0)) - softplus(-n)) / (2.0 * n);
  return (raw - lo * x) / (hi - lo);
}

double SigmoidRamp::tau(double t) const {
  t = std::clamp(t, 0.0, duration_);
  const double t_out = duration_ - ramp_out_;
  if (ramp_in_ > 0.0 && t < ramp_in_) return c_ * ramp_in_ * profileIntegral(t / ramp_in_, n_);
  if (ramp_out_ > 0.0 && t > t_out)
    return duration_ - c_ * ramp_out_ * profileIntegral((duration_ - t) / ramp_out_, n_);
  return c_ * (0.5 * ramp_in_ + (t - ramp_in_));
}

double SigmoidRamp::rate(double t) const {
  t = std::clamp(t, 0.0, duration_);
  if (ramp_in_ > 0.0 && t < ramp_in_) return c_ * profile(t / ramp_in_, n_);
  if (ramp_out_ > 0.0 && t > duration_ - ramp_out_) return c_ * profile((duration_ - t) / ramp_out_, n_);
  return c_;
}

}  // namespace aramis::trajectory
