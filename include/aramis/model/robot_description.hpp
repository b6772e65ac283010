#pragma once
// A robot type as data (models/robots/*.json, schema in docs/formats/robot.md).
#include <filesystem>
#include <string>

#include "aramis/kinematics/dh_chain.hpp"
#include "aramis/kinematics/robot_ik.hpp"

namespace aramis {

struct RobotDescription {
  std::string name;     // "melfa6sl"
  std::string vendor;   // "Mitsubishi"
  std::string model;    // "RV-6SL"
  kin::DhChain chain;
  kin::Branch preferred_branch;  // the branch used when no current posture is known
  kin::Joints home = kin::Joints::Zero();
  double controller_cycle_s = 0.00711;
  std::string joint_names[kin::kRobotDof];

  static RobotDescription load(const std::filesystem::path& file);
  // "melfa6sl", "kr6" or a path.
  static RobotDescription loadNamed(const std::string& name_or_path);
};

}  // namespace aramis
