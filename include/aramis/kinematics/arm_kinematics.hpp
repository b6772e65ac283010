#pragma once
// One manipulator of the set-up: a robot on its gantry mounting bearing an
// instrument through a port. Full IK from a desired tip pose (frame V, basis
// frame 0) to robot and instrument joints: trocar kinematics (3.3.4), the
// excentricity compensation (3.3.6), the A.1 frame conversion with the
// calibration displacement, then the robot's closed-form IK.
#include <string>

#include "aramis/kinematics/robot_ik.hpp"
#include "aramis/kinematics/trocar.hpp"

namespace aramis::kinematics {

struct ArmJoints {
  Joints robot = Joints::Zero();
  InstrumentJoints instrument;
};

struct ArmSolution {
  bool ok = false;
  ArmJoints joints;
  Transform basis_T_flange = Transform::Identity();
  TrocarSolution trocar;
  IkResult robot;
  std::string message;  // names the stage that failed and why
};

class ArmKinematics {
 public:
  ArmKinematics(const DhChain& chain, const RobotMounting& mounting, const InstrumentGeometry& instrument,
                const Vector3& port_mm, const Excentricity& excentricity = {}, bool robot_roll = false);

  // The solution continuous with `current` (robot branch and wrist yaw branch).
  ArmSolution solve(const Transform& basis_T_tip, const ArmJoints& current) const;
  Transform tipPose(const ArmJoints& joints) const;
  Transform flangePose(const Joints& robot) const;  // basis frame

  const SphericalWristIk& robotIk() const { return ik_; }
  const TrocarKinematics& trocar() const { return trocar_; }
  const RobotMounting& mounting() const { return mounting_; }

 private:
  SphericalWristIk ik_;
  RobotMounting mounting_;
  Transform robot_T_basis_;
  TrocarKinematics trocar_;
};

}  // namespace aramis::kinematics
