#pragma once
// Coin3D view of an instrument in the flange frame: the shaft, a thin cylinder
// from the flange along z of the instrument frame I (= flange frame tilted by the
// excentricity, thesis 3.3.6) of the shaft length, a wrist sphere at its end and
// a short tip. Rigid for now (instrument joints are not drawn yet). The wrist
// sphere's separator is named "wrist": its first child places it at L.
#include <Inventor/SbColor.h>

#include "aramis/kinematics/trocar.hpp"
#include "aramis/model/instrument_description.hpp"

class SoSeparator;

namespace aramis::view {

struct InstrumentViewStyle {
  SbColor shaft_color{0.80f, 0.82f, 0.85f};  // steel
  SbColor wrist_color{0.15f, 0.15f, 0.17f};
  SbColor housing_color{0.30f, 0.45f, 0.75f};  // the sterile adapter box on the flange
};

class SoInstrumentView {
 public:
  SoInstrumentView(const InstrumentDescription& instrument, const kin::Excentricity& excentricity,
                   const InstrumentViewStyle& style = {});
  ~SoInstrumentView();
  SoInstrumentView(const SoInstrumentView&) = delete;
  SoInstrumentView& operator=(const SoInstrumentView&) = delete;

  // Drawn in the flange frame; add it under SoRobotView::flangeGroup().
  SoSeparator* root() const { return root_; }
  // flange_T_instrument (the excentricity tilt).
  const kin::Transform& flangeTInstrument() const { return flange_T_instrument_; }

 private:
  kin::Transform flange_T_instrument_;
  SoSeparator* root_;
};

}  // namespace aramis::view
