#pragma once
// System calibration of thesis 3.3.6.
//
// Error model (eq. 3.6): the reference robot R1 stands exactly where the CAD
// model says; every other robot R2 is displaced from its nominal mounting by a
// transform D (the set-up's "calibration" entry, RobotMounting::displacement).
// D is measured with a calibration trihedron C mounted on R1's flange: R2 touches
// its ends with its tip, which gives C in R2's frame, and (eq. 3.7)
//   0_T_C = 0_T_R1 . R1_T_F(q1) . F_T_C  =  0_T_mount2 . D . mount_T_R2 . R2_T_C.
// The instrument's excentricity (fig. 3.18) is compensated separately in the
// trocar kinematics (Excentricity).
#include <string>
#include <vector>

#include "aramis/kinematics/frame.hpp"

namespace aramis::kinematics {

struct RigidFit {
  bool ok = false;
  Transform a_T_b = Transform::Identity();  // maps points given in b into a
  double rms_mm = 0.0;                      // residual of the fit
  std::string message;
};

// Least-squares rigid transform (Kabsch/Umeyama without scale) with
// points_a[i] ~ a_T_b * points_b[i]. Needs three or more points not on one line.
RigidFit fitRigid(const std::vector<Vector3>& points_a, const std::vector<Vector3>& points_b);

// D of eq. 3.6 from the calibration frame in the basis (through R1) and in
// R2's robot frame (from the touched points).
Transform mountingDisplacement(const RobotMounting& nominal, const Transform& basis_T_calib,
                               const Transform& robot_T_calib);

// The whole procedure: trihedron points known in C, touched in R2's frame.
struct CalibrationResult {
  bool ok = false;
  Transform displacement = Transform::Identity();
  double rms_mm = 0.0;
  std::string message;
};
CalibrationResult calibrateMounting(const RobotMounting& nominal, const Transform& basis_T_calib,
                                    const std::vector<Vector3>& trihedron_points_calib,
                                    const std::vector<Vector3>& touched_points_robot);

}  // namespace aramis::kinematics
