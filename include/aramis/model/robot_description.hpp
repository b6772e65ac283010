#pragma once
// A robot type as data (models/robots/*.json, schema in docs/formats/robot.md).
#include <filesystem>
#include <string>
#include <vector>

#include "aramis/kinematics/dh_chain.hpp"
#include "aramis/kinematics/robot_ik.hpp"

namespace aramis::model {

// One collision box of the robot (thesis 3.2, fig. 3.7), rigid in the frame of DH link `link` (0 = base .. 6 =
// flange, the frames of DhChain::linkFrames): centre and orientation in that frame, half extents in mm.
struct LinkBox {
  std::string name;  // "upper-arm"; default "link<i>"
  int link = 0;
  kinematics::Transform link_T_box = kinematics::Transform::Identity();
  kinematics::Vector3 half_mm = kinematics::Vector3::Zero();
};

struct RobotDescription {
  std::string name;    // "melfa6sl"
  std::string vendor;  // "Mitsubishi"
  std::string model;   // "RV-6SL"
  kinematics::DhChain chain;
  kinematics::Branch preferred_branch;  // the branch used when no current posture is known
  kinematics::Joints home = kinematics::Joints::Zero();
  double controller_cycle_s = 0.00711;
  std::string joint_names[kinematics::kRobotDof];
  std::vector<LinkBox> collision_boxes;  // "collision" (docs/formats/robot.md); empty when the file has none

  static RobotDescription load(const std::filesystem::path& file);
  // "melfa6sl", "kr6" or a path.
  static RobotDescription loadNamed(const std::string& name_or_path);
};

}  // namespace aramis::model
