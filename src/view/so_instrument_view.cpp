#include "aramis/view/so_instrument_view.hpp"

#include <Inventor/nodes/SoMaterial.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoTransform.h>

#include "aramis/view/coin_conversions.hpp"
#include "aramis/view/so_primitives.hpp"

namespace aramis::view {

SoInstrumentView::SoInstrumentView(const InstrumentDescription& instrument, const kin::Excentricity& excentricity,
                                   const InstrumentViewStyle& style)
    : flange_T_instrument_(
          kin::makeTransform(excentricity.tilt(instrument.geometry.shaft_length_mm), kin::Vector3::Zero())),
      root_(new SoSeparator) {
  root_->ref();
  root_->setName(SbName("instrument"));
  auto* tilt = new SoTransform;
  tilt->rotation = toSbRotation(flange_T_instrument_.linear());
  root_->addChild(tilt);

  const auto length = static_cast<float>(instrument.geometry.shaft_length_mm);
  const auto radius = static_cast<float>(0.5 * instrument.shaft_diameter_mm);
  // The instrument's drive housing on the flange, then the shaft along z_I.
  root_->addChild(makeMaterial(style.housing_color, 0.4f));
  root_->addChild(makeBox(kin::translation(kin::Vector3(0.0, 0.0, 30.0)), kin::Vector3(40.0, 30.0, 30.0)));
  root_->addChild(makeMaterial(style.shaft_color, 0.9f));
  root_->addChild(makeSegment(SbVec3f(0.0f, 0.0f, 0.0f), SbVec3f(0.0f, 0.0f, length), radius));
  root_->addChild(makeMaterial(style.wrist_color, 0.5f));
  SoSeparator* wrist = makeSphere(SbVec3f(0.0f, 0.0f, length), 1.3f * radius);  // the wrist joint L
  wrist->setName(SbName("wrist"));
  root_->addChild(wrist);
  if (instrument.has_wrist) {
    const auto wrist_length = static_cast<float>(instrument.geometry.wrist_length_mm);
    root_->addChild(
        makeSegment(SbVec3f(0.0f, 0.0f, length), SbVec3f(0.0f, 0.0f, length + wrist_length), 0.6f * radius));
  }
}

SoInstrumentView::~SoInstrumentView() { root_->unref(); }

}  // namespace aramis::view
