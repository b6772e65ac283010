#include "aramis/view/so_robot_view.hpp"

#include <Inventor/nodes/SoMaterial.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoTransform.h>

#include "aramis/view/coin_conversions.hpp"
#include "aramis/view/so_primitives.hpp"

namespace aramis::view {

namespace {

void place(SoTransform* node, const kinematics::Transform& basis_T_x) {
  node->translation = toSbVec3f(basis_T_x.translation());
  node->rotation = toSbRotation(basis_T_x.linear());
}

}  // namespace

SoRobotView::SoRobotView(const kinematics::DhChain& chain, const kinematics::Transform& basis_T_robot,
                         const std::string& name, const RobotViewStyle& style)
    : chain_(chain), basis_T_robot_(basis_T_robot), root_(new SoSeparator) {
  root_->ref();
  root_->setName(SbName(name.c_str()));
  SoMaterial* link_material = makeMaterial(style.link_color, 0.5f);
  SoMaterial* joint_material = makeMaterial(style.joint_color, 0.6f);
  const auto& rows = chain_.standardRows();
  for (int i = 0; i <= kinematics::kRobotDof; ++i) {
    // Frame i carries: the joint sphere at its origin, the a_i segment that ends
    // there (along x_i, standard DH) and the d_{i+1} segment that starts there
    // (along z_i). Both are rigid in frame i whatever the joint angles.
    auto* frame = new SoSeparator;
    auto* transform = new SoTransform;
    transform->setName(SbName((name + "_link" + std::to_string(i)).c_str()));
    link_transforms_[static_cast<std::size_t>(i)] = transform;
    frame->addChild(transform);
    frame->addChild(joint_material);
    if (i == 0) {
      frame->addChild(
          makeSegment(SbVec3f(0.0f, 0.0f, -style.base_height_mm), SbVec3f(0.0f, 0.0f, 0.0f), style.base_radius_mm));
    }
    if (i < kinematics::kRobotDof) frame->addChild(makeSphere(SbVec3f(0.0f, 0.0f, 0.0f), style.joint_radius_mm));
    frame->addChild(link_material);
    if (i > 0) {
      const auto a = static_cast<float>(rows[static_cast<std::size_t>(i - 1)].a_mm);
      frame->addChild(makeSegment(SbVec3f(-a, 0.0f, 0.0f), SbVec3f(0.0f, 0.0f, 0.0f), style.link_radius_mm));
    }
    if (i < kinematics::kRobotDof) {
      const auto d = static_cast<float>(rows[static_cast<std::size_t>(i)].d_mm);
      frame->addChild(makeSegment(SbVec3f(0.0f, 0.0f, 0.0f), SbVec3f(0.0f, 0.0f, d), style.link_radius_mm));
    } else {
      // The flange plate.
      frame->addChild(joint_material);
      frame->addChild(makeSegment(SbVec3f(0.0f, 0.0f, -12.0f), SbVec3f(0.0f, 0.0f, 0.0f), 0.8f * style.link_radius_mm));
      flange_group_ = new SoSeparator;
      frame->addChild(flange_group_);
    }
    root_->addChild(frame);
  }
  setJoints(joints_);
}

SoRobotView::~SoRobotView() { root_->unref(); }

void SoRobotView::setJoints(const kinematics::Joints& q) {
  joints_ = q;
  const auto robot_T_links = chain_.linkFrames(q);
  for (std::size_t i = 0; i < robot_T_links.size(); ++i) place(link_transforms_[i], basis_T_robot_ * robot_T_links[i]);
}

}  // namespace aramis::view
