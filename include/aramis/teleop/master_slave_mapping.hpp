#pragma once
// Stylus to virtual instrument (thesis 3.3.3, eq. before fig. 3.12):
//   0_V T = 0_P T * P_V T * Y_V T
// 0_P T places the PHANToM frame P in the basis frame 0 (rotation from the
// program file, translation set when the master is clutched in so that the
// instrument does not jump), P_V T is the stylus pose with its translation
// scaled by the motion scale and its rotation turned by -90 degrees about y so
// that x_V points along the stylus (the stylus points along its own z axis), and
// Y_V T is the per-instrument offset, a translation in the stylus frame.
// On top of the mapping: a tip speed limit and a spherical workspace limit.
#include "aramis/kinematics/frame.hpp"

namespace aramis::teleop {

struct MappingParams {
  kinematics::Matrix3 basis_R_phantom = kinematics::Matrix3::Identity();   // rotation of 0_P T
  double motion_scale = 0.5;                                               // tip mm per stylus mm
  kinematics::Vector3 instrument_offset_mm = kinematics::Vector3::Zero();  // Y_V T (stylus frame)
  double max_tip_speed_mm_s = 150.0;
  kinematics::Vector3 workspace_centre_mm = kinematics::Vector3(0.0, 1050.0, 0.0);
  double workspace_radius_mm = 80.0;
};

// The thesis' 0_P T rotation: x_P -> z_0, y_P -> y_0, z_P -> -x_0.
kinematics::Matrix3 thesisBasisRPhantom();
// Ry(-90 deg): carries x onto the stylus' pointing axis z.
kinematics::Matrix3 stylusToInstrumentRotation();

struct MappedTip {
  kinematics::Transform basis_T_tip = kinematics::Transform::Identity();
  bool speed_limited = false;
  bool workspace_limited = false;
};

class MasterSlaveMapping {
 public:
  explicit MasterSlaveMapping(const MappingParams& params);

  // Clutch-in: choose the translation of 0_P T so that the stylus maps onto `basis_T_tip` now.
  // With reset_orientation (the PHANToM reset of thesis 3.4.2 at connection and snap clutch-in),
  // also a rotation appended to P_V T so that the orientations agree now.
  void engage(const kinematics::Transform& phantom_T_stylus, const kinematics::Transform& basis_T_tip,
              bool reset_orientation = false);
  // The virtual instrument pose for a stylus pose, without limits.
  kinematics::Transform map(const kinematics::Transform& phantom_T_stylus) const;
  // The pose to command this cycle: the mapped pose, moved at most max speed * dt from
  // `previous` and kept inside the workspace sphere.
  MappedTip command(const kinematics::Transform& phantom_T_stylus, const kinematics::Transform& previous,
                    double dt_s) const;

  // The stylus' orientation in the basis frame as the operator holds it: 0_P R * P_V R, without the rotation a
  // PHANToM reset appended at an earlier clutch-in (what the snap-mode cue compares, thesis 3.4.2).
  kinematics::Matrix3 stylusOrientation(const kinematics::Transform& phantom_T_stylus) const;
  // Orientation difference (equivalent angle-axis angle, rad) between stylusOrientation() and an instrument
  // orientation: the snap-mode criterion and cue (thesis 3.4.2).
  double orientationError(const kinematics::Transform& phantom_T_stylus,
                          const kinematics::Transform& basis_T_tip) const;

  const MappingParams& params() const { return params_; }
  const kinematics::Vector3& placement() const { return basis_p_phantom_; }

 private:
  MappingParams params_;
  kinematics::Vector3 basis_p_phantom_ = kinematics::Vector3::Zero();  // translation of 0_P T
  kinematics::Matrix3 orientation_reset_ = kinematics::Matrix3::Identity();
};

}  // namespace aramis::teleop
