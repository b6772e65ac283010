#include "aramis/teleop/force_feedback.hpp"

#include <stdexcept>

namespace aramis::teleop {

ForceFeedback::ForceFeedback(const ForceFeedbackParams& params, const kinematics::Matrix3& basis_R_phantom)
    : params_(params), phantom_R_basis_(basis_R_phantom.transpose()), fade_(params.fade_in_s) {
  if (!(params.amplification > 0.0)) throw std::invalid_argument("force feedback: amplification must be positive");
  if (!(params.peak_force_n > 0.0)) throw std::invalid_argument("force feedback: peak_force_n must be positive");
}

kinematics::Vector3 ForceFeedback::step(const kinematics::Vector3& gauge_force_n,
                                        const kinematics::Matrix3& basis_R_gauge, double dt_s) {
  const double fade = fade_.update(enabled_, dt_s);
  if (fade <= 0.0 || !gauge_force_n.allFinite()) return kinematics::Vector3::Zero();
  kinematics::Vector3 f = phantom_R_basis_ * (basis_R_gauge * gauge_force_n) * (params_.amplification * fade);
  const double magnitude = f.norm();
  if (magnitude > params_.peak_force_n) f *= params_.peak_force_n / magnitude;
  return f;
}

}  // namespace aramis::teleop
