#pragma once
// Acceleration and deceleration of thesis eq. 3.8 as a time warp (docs/trajectory.md).
//
// Eq. 3.8: v_a(t) = v_c / (1 + e^{n (1 - 2t/t_a)}) and v_d(t) = v_c / (1 + e^{-n (1 - 2t/t_d)}). We use the
// logistic normalised to run exactly from 0 to v_c over [0, t_a] (F(x) = (s(n(2x-1)) - s(-n)) / (s(n) - s(-n)),
// s the logistic), so that the robot starts and stops at exactly zero speed; like eq. 3.8 it is point-symmetric
// about t_a / 2, so the path covered while accelerating is exactly t_a v_c / 2 (the thesis' property).
//
// A segment of duration T with a ramp-in of t_a and a ramp-out of t_d (either may be 0) maps its clock
// t in [0, T] to the curve time tau(t) in [0, T]: dtau/dt = c F(t / t_a) during the ramp-in, c in between and
// c F((T - t) / t_d) during the ramp-out, with c = T / (T - t_a/2 - t_d/2) so that tau(T) = T (every
// key-frame is reached exactly at its time). All in closed form (softplus), no numeric integration.
namespace aramis::trajectory {

class SigmoidRamp {
 public:
  SigmoidRamp() = default;
  // Requires T > 0, t_a, t_d >= 0, t_a + t_d <= T, n > 0.
  SigmoidRamp(double duration_s, double ramp_in_s, double ramp_out_s, double n);

  double duration() const { return duration_; }
  double rampIn() const { return ramp_in_; }
  double rampOut() const { return ramp_out_; }
  double cruiseRate() const { return c_; }  // dtau/dt between the ramps

  double tau(double t) const;   // curve time at segment clock t (clamped to [0, T])
  double rate(double t) const;  // dtau/dt

  // The normalised logistic F of eq. 3.8 and its integral over [0, x] (x in [0, 1]).
  static double profile(double x, double n);
  static double profileIntegral(double x, double n);

 private:
  double duration_ = 1.0, ramp_in_ = 0.0, ramp_out_ = 0.0, n_ = 6.0, c_ = 1.0;
};

}  // namespace aramis::trajectory
