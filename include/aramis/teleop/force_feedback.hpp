#pragma once
// Force feedback (thesis 3.1.3, 3.3.5, 3.4.1): a force measured at the instrument
// (gauge frame G) is carried into the basis frame and from there into the
// PHANToM frame P of the connected master, amplified (x1, x2, ...), faded in
// after it is switched on, and clamped to the device's peak force. The device
// itself switches off near the singular axis (kinematics::PhantomKinematics::servoTorques).
// Forces can be switched on and off while running.
#include "aramis/kinematics/frame.hpp"
#include "aramis/kinematics/phantom.hpp"

namespace aramis::teleop {

struct ForceFeedbackParams {
  double amplification = 1.0;
  double fade_in_s = 1.0;
  double peak_force_n = 8.5;
};

class ForceFeedback {
 public:
  ForceFeedback(const ForceFeedbackParams& params, const kinematics::Matrix3& basis_R_phantom);

  void setEnabled(bool on) { enabled_ = on; }
  bool enabled() const { return enabled_; }

  // One servo frame: the force to display (frame P, N) for a gauge force and the gauge frame's
  // orientation in the basis frame (from the instrument's frames).
  kinematics::Vector3 step(const kinematics::Vector3& gauge_force_n, const kinematics::Matrix3& basis_R_gauge,
                           double dt_s);
  double fadeFactor() const { return fade_.factor(); }

 private:
  ForceFeedbackParams params_;
  kinematics::Matrix3 phantom_R_basis_;
  kinematics::ForceFadeIn fade_;
  bool enabled_ = false;
};

}  // namespace aramis::teleop
