#include "aramis/view/so_instrument_view.hpp"

#include <Inventor/nodes/SoMaterial.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoTransform.h>

#include <cmath>

#include "aramis/view/coin_conversions.hpp"
#include "aramis/view/so_primitives.hpp"

namespace aramis::view {

namespace {

constexpr double kJawFraction = 0.45;  // drawn jaw length, of the wrist link

void setTransform(SoTransform* node, const kinematics::Transform& t) {
  node->translation = toSbVec3f(t.translation());
  node->rotation = toSbRotation(t.linear());
}

}  // namespace

SoInstrumentView::SoInstrumentView(const model::InstrumentDescription& instrument,
                                   const kinematics::Excentricity& excentricity, const InstrumentViewStyle& style)
    : flange_T_instrument_(kinematics::makeTransform(excentricity.tilt(instrument.geometry.shaft_length_mm),
                                                     kinematics::Vector3::Zero())),
      // The frames along the instrument do not depend on the port: any port gives them in the flange frame.
      kinematics_(instrument.geometry, kinematics::Vector3::Zero(), excentricity),
      has_wrist_(instrument.has_wrist),
      wrist_length_mm_(instrument.geometry.wrist_length_mm),
      root_(new SoSeparator) {
  root_->ref();
  root_->setName(SbName("instrument"));
  base_ = new SoTransform;  // flange -> I: the excentricity tilt and the shaft roll
  root_->addChild(base_);

  const auto length = static_cast<float>(instrument.geometry.shaft_length_mm);
  radius_ = static_cast<float>(0.5 * instrument.shaft_diameter_mm);
  // The instrument's drive housing on the flange, then the shaft along z_I.
  root_->addChild(makeMaterial(style.housing_color, 0.4f));
  root_->addChild(
      makeBox(kinematics::translation(kinematics::Vector3(0.0, 0.0, 30.0)), kinematics::Vector3(40.0, 30.0, 30.0)));
  root_->addChild(makeMaterial(style.shaft_color, 0.9f));
  root_->addChild(makeSegment(SbVec3f(0.0f, 0.0f, 0.0f), SbVec3f(0.0f, 0.0f, length), radius_));
  root_->addChild(makeMaterial(style.wrist_color, 0.5f));
  buildWrist();
  setJoints({});
}

// The wrist joint L (a sphere), the wrist link L -> V along x_L and, at V (turned by the jaws' mean angle), the two
// jaws opened by the fingers' difference.
void SoInstrumentView::buildWrist() {
  auto* wrist = new SoSeparator;
  wrist->setName(SbName("wrist"));
  wrist_ = new SoTransform;  // I -> L
  wrist->addChild(wrist_);
  root_->addChild(wrist);
  // A camera (no wrist) ends in its optics: nothing is drawn around them, so that the endoscope's view, which
  // looks out of this frame, is not inside a sphere. The frame stays (the shaft's end, where views find the tip).
  if (!has_wrist_) return;
  wrist->addChild(makeSphere(SbVec3f(0.0f, 0.0f, 0.0f), 1.3f * radius_));
  const auto l = static_cast<float>(wrist_length_mm_);
  wrist->addChild(makeSegment(SbVec3f(0.0f, 0.0f, 0.0f), SbVec3f(l, 0.0f, 0.0f), 0.6f * radius_));
  auto* jaws = new SoSeparator;
  jaws->setName(SbName("jaws"));
  tip_ = new SoTransform;  // L -> V
  jaws->addChild(tip_);
  for (SoTransform*& finger : fingers_) {
    auto* f = new SoSeparator;
    finger = new SoTransform;
    f->addChild(finger);
    f->addChild(makeSegment(SbVec3f(0.0f, 0.0f, 0.0f), SbVec3f(static_cast<float>(kJawFraction) * l, 0.0f, 0.0f),
                            0.35f * radius_));
    jaws->addChild(f);
  }
  wrist->addChild(jaws);
}

void SoInstrumentView::setJoints(const kinematics::InstrumentJoints& joints, double opening_rad) {
  joints_ = joints;
  const std::array<kinematics::Transform, 3> f =
      kinematics_.instrumentFrames(kinematics::Transform::Identity(), joints);
  setTransform(base_, f[0]);
  setTransform(wrist_, f[0].inverse() * f[1]);
  if (!has_wrist_) return;
  setTransform(tip_, f[1].inverse() * f[2]);
  // The jaws pivot about y_V (the yaw axis), each half the opening away from x_V; they start behind V so that
  // their closed ends meet at V.
  const double half = 0.5 * std::max(0.0, opening_rad);
  const double back = kJawFraction * wrist_length_mm_;
  for (int k = 0; k < 2; ++k) {
    const double a = k == 0 ? half : -half;
    const kinematics::Matrix3 r = Eigen::AngleAxisd(a, kinematics::Vector3::UnitY()).toRotationMatrix();
    setTransform(fingers_[static_cast<std::size_t>(k)],
                 kinematics::makeTransform(r, r * kinematics::Vector3(-back, 0.0, 0.0)));
  }
}

SoInstrumentView::~SoInstrumentView() { root_->unref(); }

}  // namespace aramis::view
