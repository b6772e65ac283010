#include "aramis/teleop/master_slave_mapping.hpp"

#include <algorithm>
#include <stdexcept>

namespace aramis::teleop {

kin::Matrix3 thesisBasisRPhantom() {
  kin::Matrix3 r;
  r << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  return r;
}

kin::Matrix3 stylusToInstrumentRotation() {
  return Eigen::AngleAxisd(-kin::kPi / 2.0, kin::Vector3::UnitY()).toRotationMatrix();
}

MasterSlaveMapping::MasterSlaveMapping(const MappingParams& params) : params_(params) {
  if (!(params.motion_scale > 0.0)) throw std::invalid_argument("mapping: motion_scale must be positive");
  if (!(params.max_tip_speed_mm_s > 0.0)) throw std::invalid_argument("mapping: max_tip_speed_mm_s must be positive");
  if (!(params.workspace_radius_mm > 0.0)) throw std::invalid_argument("mapping: workspace_radius_mm must be positive");
  const kin::Matrix3& r = params.basis_R_phantom;
  if (!((r.transpose() * r - kin::Matrix3::Identity()).norm() < 1e-6 && r.determinant() > 0.0))
    throw std::invalid_argument("mapping: basis_R_phantom is not a rotation");
}

kin::Transform MasterSlaveMapping::map(const kin::Transform& phantom_T_stylus) const {
  kin::Transform p_t_v = kin::Transform::Identity();
  p_t_v.linear() = phantom_T_stylus.linear() * stylusToInstrumentRotation() * orientation_reset_;
  p_t_v.translation() = params_.motion_scale * phantom_T_stylus.translation();
  const kin::Transform basis_t_p = kin::makeTransform(params_.basis_R_phantom, basis_p_phantom_);
  return basis_t_p * p_t_v * kin::translation(params_.instrument_offset_mm);
}

void MasterSlaveMapping::engage(const kin::Transform& phantom_T_stylus, const kin::Transform& basis_T_tip,
                                bool reset_orientation) {
  if (reset_orientation) {
    orientation_reset_ = kin::Matrix3::Identity();
    const kin::Matrix3 mapped = params_.basis_R_phantom * phantom_T_stylus.linear() * stylusToInstrumentRotation();
    orientation_reset_ = mapped.transpose() * basis_T_tip.linear();
  }
  basis_p_phantom_ = kin::Vector3::Zero();
  basis_p_phantom_ = basis_T_tip.translation() - map(phantom_T_stylus).translation();
}

MappedTip MasterSlaveMapping::command(const kin::Transform& phantom_T_stylus, const kin::Transform& previous,
                                      double dt_s) const {
  MappedTip out;
  out.basis_T_tip = map(phantom_T_stylus);
  kin::Vector3 p = out.basis_T_tip.translation();
  const kin::Vector3 step = p - previous.translation();
  const double max_step = params_.max_tip_speed_mm_s * std::max(dt_s, 0.0);
  if (step.norm() > max_step) {
    p = previous.translation() + step * (max_step / step.norm());
    out.speed_limited = true;
  }
  const kin::Vector3 from_centre = p - params_.workspace_centre_mm;
  if (from_centre.norm() > params_.workspace_radius_mm) {
    p = params_.workspace_centre_mm + from_centre * (params_.workspace_radius_mm / from_centre.norm());
    out.workspace_limited = true;
  }
  out.basis_T_tip.translation() = p;
  return out;
}

kin::Matrix3 MasterSlaveMapping::stylusOrientation(const kin::Transform& phantom_T_stylus) const {
  return params_.basis_R_phantom * phantom_T_stylus.linear() * stylusToInstrumentRotation();
}

double MasterSlaveMapping::orientationError(const kin::Transform& phantom_T_stylus,
                                            const kin::Transform& basis_T_tip) const {
  const kin::Quaternion a(stylusOrientation(phantom_T_stylus));
  const kin::Quaternion b(basis_T_tip.linear());
  return a.angularDistance(b);
}

}  // namespace aramis::teleop
