#pragma once
// Coin3D view of one serial robot drawn from its DH geometry: per link frame a
// joint sphere and the DH segments (d along z of frame i-1, a along x of frame i),
// so the drawing is exactly the kinematic model. Each link frame has its own
// SoTransform holding basis_T_link_i; setJoints() recomputes them from the chain.
// Tools (instruments) attach under flangeGroup(), which moves with link 6.
#include <array>
#include <string>

#include <Inventor/SbColor.h>

#include "aramis/kinematics/dh_chain.hpp"

class SoSeparator;
class SoTransform;

namespace aramis::view {

struct RobotViewStyle {
  SbColor link_color{0.91f, 0.54f, 0.17f};   // orange links
  SbColor joint_color{0.25f, 0.28f, 0.31f};  // dark grey joints and base
  float link_radius_mm = 38.0f;
  float joint_radius_mm = 52.0f;
  float base_radius_mm = 110.0f;
  float base_height_mm = 60.0f;  // pedestal plate behind the base frame (along -z of frame 0)
};

class SoRobotView {
 public:
  // name prefixes the node names ("<name>_link3") so tests and pickers find them.
  SoRobotView(const kinematics::DhChain& chain, const kinematics::Transform& basis_T_robot, const std::string& name,
              const RobotViewStyle& style = {});
  ~SoRobotView();
  SoRobotView(const SoRobotView&) = delete;
  SoRobotView& operator=(const SoRobotView&) = delete;

  SoSeparator* root() const { return root_; }
  // Tools hang here: children are drawn in the flange frame (link 6).
  SoSeparator* flangeGroup() const { return flange_group_; }

  void setJoints(const kinematics::Joints& q);
  const kinematics::Joints& joints() const { return joints_; }
  const kinematics::Transform& basisTRobot() const { return basis_T_robot_; }
  // basis_T_link_i for i = 0 (base) .. 6 (flange).
  SoTransform* linkTransform(int i) const { return link_transforms_.at(static_cast<std::size_t>(i)); }

 private:
  kinematics::DhChain chain_;
  kinematics::Transform basis_T_robot_;
  kinematics::Joints joints_ = kinematics::Joints::Zero();
  SoSeparator* root_;
  SoSeparator* flange_group_ = nullptr;
  std::array<SoTransform*, kinematics::kRobotDof + 1> link_transforms_{};
};

}  // namespace aramis::view
