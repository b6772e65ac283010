#include "aramis/teleop/master_slave_mapping.hpp"

#include <algorithm>
#include <stdexcept>

namespace aramis::teleop {

kinematics::Matrix3 thesisBasisRPhantom() {
  kinematics::Matrix3 r;
  r << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  return r;
}

kinematics::Matrix3 stylusToInstrumentRotation() {
  return Eigen::AngleAxisd(-kinematics::kPi / 2.0, kinematics::Vector3::UnitY()).toRotationMatrix();
}

MasterSlaveMapping::MasterSlaveMapping(const MappingParams& params) : params_(params) {
  if (!(params.motion_scale > 0.0)) throw std::invalid_argument("mapping: motion_scale must be positive");
  if (!(params.max_tip_speed_mm_s > 0.0)) throw std::invalid_argument("mapping: max_tip_speed_mm_s must be positive");
  if (!(params.workspace_radius_mm > 0.0)) throw std::invalid_argument("mapping: workspace_radius_mm must be positive");
  const kinematics::Matrix3& r = params.basis_R_phantom;
  if (!((r.transpose() * r - kinematics::Matrix3::Identity()).norm() < 1e-6 && r.determinant() > 0.0))
    throw std::invalid_argument("mapping: basis_R_phantom is not a rotation");
}

kinematics::Transform MasterSlaveMapping::map(const kinematics::Transform& phantom_T_stylus) const {
  kinematics::Transform p_t_v = kinematics::Transform::Identity();
  p_t_v.linear() = phantom_T_stylus.linear() * stylusToInstrumentRotation() * orientation_reset_;
  p_t_v.translation() = params_.motion_scale * phantom_T_stylus.translation();
  const kinematics::Transform basis_t_p = kinematics::makeTransform(params_.basis_R_phantom, basis_p_phantom_);
  return basis_t_p * p_t_v * kinematics::translation(params_.instrument_offset_mm);
}

void MasterSlaveMapping::engage(const kinematics::Transform& phantom_T_stylus, const kinematics::Transform& basis_T_tip,
                                bool reset_orientation) {
  if (reset_orientation) {
    orientation_reset_ = kinematics::Matrix3::Identity();
    const kinematics::Matrix3 mapped =
        params_.basis_R_phantom * phantom_T_stylus.linear() * stylusToInstrumentRotation();
    orientation_reset_ = mapped.transpose() * basis_T_tip.linear();
  }
  basis_p_phantom_ = kinematics::Vector3::Zero();
  basis_p_phantom_ = basis_T_tip.translation() - map(phantom_T_stylus).translation();
}

MappedTip MasterSlaveMapping::command(const kinematics::Transform& phantom_T_stylus,
                                      const kinematics::Transform& previous, double dt_s) const {
  MappedTip out;
  out.basis_T_tip = map(phantom_T_stylus);
  kinematics::Vector3 p = out.basis_T_tip.translation();
  const kinematics::Vector3 step = p - previous.translation();
  const double max_step = params_.max_tip_speed_mm_s * std::max(dt_s, 0.0);
  if (step.norm() > max_step) {
    p = previous.translation() + step * (max_step / step.norm());
    out.speed_limited = true;
  }
  const kinematics::Vector3 from_centre = p - params_.workspace_centre_mm;
  if (from_centre.norm() > params_.workspace_radius_mm) {
    p = params_.workspace_centre_mm + from_centre * (params_.workspace_radius_mm / from_centre.norm());
    out.workspace_limited = true;
  }
  out.basis_T_tip.translation() = p;
  return out;
}

kinematics::Matrix3 MasterSlaveMapping::stylusOrientation(const kinematics::Transform& phantom_T_stylus) const {
  return params_.basis_R_phantom * phantom_T_stylus.linear() * stylusToInstrumentRotation();
}

double MasterSlaveMapping::orientationError(const kinematics::Transform& phantom_T_stylus,
                                            const kinematics::Transform& basis_T_tip) const {
  const kinematics::Quaternion a(stylusOrientation(phantom_T_stylus));
  const kinematics::Quaternion b(basis_T_tip.linear());
  return a.angularDistance(b);
}

}  // namespace aramis::teleop
