#include "so_console_views.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include <Inventor/nodes/SoCube.h>
#include <Inventor/nodes/SoCylinder.h>
#include <Inventor/nodes/SoMaterial.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoSwitch.h>
#include <Inventor/nodes/SoTransform.h>

#include "aramis/view/coin_conversions.hpp"
#include "aramis/view/so_primitives.hpp"

namespace aramis::gui {

namespace {

const SbColor kDeviceColor(0.85f, 0.80f, 0.35f);  // the PHANToM's yellow housing
const SbColor kStylusColor(0.20f, 0.20f, 0.22f);
const SbColor kButtonOff(0.70f, 0.70f, 0.72f);
const SbColor kButtonOn(0.20f, 0.85f, 0.30f);
const SbColor kBoxColor(0.30f, 0.75f, 0.95f);
const SbColor kCollidingColor(0.95f, 0.15f, 0.10f);
constexpr float kStylusLengthMm = 130.0f;
constexpr float kStylusRadiusMm = 6.0f;
constexpr float kArmRadiusMm = 8.0f;

}  // namespace

SoPhantomView::SoPhantomView(const std::string& device_name, const kinematics::Transform& basis_T_p)
    : root_(new SoSeparator) {
  root_->ref();
  std::string name = device_name;  // Coin names take letters, digits and underscores
  std::replace_if(
      name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  root_->setName(SbName(name.c_str()));
  auto* place = new SoTransform;
  place->translation = view::toSbVec3f(basis_T_p.translation());
  place->rotation = view::toSbRotation(basis_T_p.linear());
  root_->addChild(place);
  root_->addChild(view::makeMaterial(kDeviceColor));
  auto* base = new SoCube;  // the device's base plate under the frame P
  base->width = 160.0f;
  base->height = 40.0f;
  base->depth = 160.0f;
  auto* base_place = new SoTransform;
  base_place->translation = SbVec3f(0.0f, -150.0f, 0.0f);
  auto* base_group = new SoSeparator;
  base_group->addChild(base_place);
  base_group->addChild(base);
  root_->addChild(base_group);
  root_->addChild(view::makeSphere(SbVec3f(0.0f, 0.0f, 0.0f), 25.0f));

  // The arm: a unit cylinder along y scaled and turned onto the line from P's origin to the stylus.
  auto* arm_group = new SoSeparator;
  arm_ = new SoTransform;
  auto* arm = new SoCylinder;
  arm->radius = kArmRadiusMm;
  arm->height = 1.0f;
  arm_group->addChild(arm_);
  arm_group->addChild(arm);
  root_->addChild(arm_group);

  auto* stylus_group = new SoSeparator;
  stylus_group->setName(SbName((name + "_stylus").c_str()));
  stylus_ = new SoTransform;
  stylus_group->addChild(stylus_);
  stylus_group->addChild(view::makeMaterial(kStylusColor));
  stylus_group->addChild(
      view::makeSegment(SbVec3f(0.0f, 0.0f, -kStylusLengthMm), SbVec3f(0.0f, 0.0f, 0.0f), kStylusRadiusMm));
  tip_material_ = view::makeMaterial(kButtonOff);
  stylus_group->addChild(tip_material_);
  stylus_group->addChild(view::makeSphere(SbVec3f(0.0f, 0.0f, -0.4f * kStylusLengthMm), 1.6f * kStylusRadiusMm));
  root_->addChild(stylus_group);
  setStylus(kinematics::Transform::Identity(), false);
}

SoPhantomView::~SoPhantomView() { root_->unref(); }

void SoPhantomView::setStylus(const kinematics::Transform& p_T_stylus, bool button) {
  stylus_->translation = view::toSbVec3f(p_T_stylus.translation());
  stylus_->rotation = view::toSbRotation(p_T_stylus.linear());
  const SbVec3f tip = view::toSbVec3f(p_T_stylus.translation());
  const float length = tip.length();
  arm_->translation = tip * 0.5f;
  arm_->rotation = length > 1e-3f ? SbRotation(SbVec3f(0.0f, 1.0f, 0.0f), tip) : SbRotation::identity();
  arm_->scaleFactor = SbVec3f(1.0f, std::max(length, 1e-3f), 1.0f);
  tip_material_->diffuseColor = button ? kButtonOn : kButtonOff;
}

SoCollisionBoxesView::SoCollisionBoxesView() : root_(new SoSwitch), group_(new SoSeparator) {
  root_->ref();
  root_->setName("collision_boxes");
  root_->addChild(group_);
  root_->whichChild = SO_SWITCH_NONE;
}

SoCollisionBoxesView::~SoCollisionBoxesView() { root_->unref(); }

void SoCollisionBoxesView::setVisible(bool visible) { root_->whichChild = visible ? 0 : SO_SWITCH_NONE; }

bool SoCollisionBoxesView::visible() const { return root_->whichChild.getValue() == 0; }

void SoCollisionBoxesView::setBoxes(const std::vector<collision::WorldBox>& boxes) {
  while (boxes_.size() < boxes.size()) {
    Box b{new SoTransform, new SoCube, view::makeMaterial(kBoxColor, 0.1f, kTransparency), new SoSwitch};
    auto* sep = new SoSeparator;
    sep->addChild(b.place);
    sep->addChild(b.material);
    sep->addChild(b.cube);
    b.on->addChild(sep);
    group_->addChild(b.on);
    boxes_.push_back(b);
  }
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    Box& b = boxes_[i];
    if (i >= boxes.size()) {
      b.on->whichChild = SO_SWITCH_NONE;
      continue;
    }
    const collision::Obb& o = boxes[i].box;
    b.on->whichChild = 0;
    b.place->translation = view::toSbVec3f(o.center);
    b.place->rotation = view::toSbRotation(o.axes);
    b.cube->width = static_cast<float>(2.0 * o.half.x());
    b.cube->height = static_cast<float>(2.0 * o.half.y());
    b.cube->depth = static_cast<float>(2.0 * o.half.z());
    const SbColor& c = boxes[i].colliding ? kCollidingColor : kBoxColor;
    if (b.material->diffuseColor[0] != c) b.material->diffuseColor = c;
  }
  shown_ = boxes.size();
}

bool SoCollisionBoxesView::highlighted(std::size_t i) const {
  return i < shown_ && boxes_[i].material->diffuseColor[0] == kCollidingColor;
}

}  // namespace aramis::gui
