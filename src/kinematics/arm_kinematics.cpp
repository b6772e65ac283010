#include "aramis/kinematics/arm_kinematics.hpp"

namespace aramis::kinematics {

ArmKinematics::ArmKinematics(const DhChain& chain, const RobotMounting& mounting, const InstrumentGeometry& instrument,
                             const Vector3& port_mm, const Excentricity& excentricity, bool robot_roll)
    : ik_(chain),
      mounting_(mounting),
      robot_T_basis_(mounting.basisTRobot().inverse()),
      trocar_(instrument, port_mm, excentricity, robot_roll) {}

ArmSolution ArmKinematics::solve(const Transform& basis_T_tip, const ArmJoints& current) const {
  ArmSolution out;
  out.trocar = trocar_.solve(basis_T_tip, current.instrument);
  if (!out.trocar.ok()) {
    out.message = std::string("trocar: ") + out.trocar.message;
    return out;
  }
  out.basis_T_flange = out.trocar.basis_T_flange;
  out.robot = ik_.solveNearest(robot_T_basis_ * out.basis_T_flange, current.robot);
  if (!out.robot.ok()) {
    out.message = std::string("robot: ") + out.robot.message;
    return out;
  }
  out.joints = {out.robot.q, out.trocar.joints};
  out.ok = true;
  return out;
}

Transform ArmKinematics::flangePose(const Joints& robot) const { return mounting_.toBasis(ik_.chain().forward(robot)); }

Transform ArmKinematics::tipPose(const ArmJoints& joints) const {
  return trocar_.tipPose(flangePose(joints.robot), joints.instrument);
}

}  // namespace aramis::kinematics
