#pragma once
// Coin3D view of an instrument in the flange frame, articulated by its joints: the shaft, a thin cylinder from
// the flange along z of the instrument frame I (= flange frame tilted by the excentricity, thesis 3.3.6, and
// turned by the shaft roll) of the shaft length; the wrist joint L at its end (a sphere, turned by the wrist
// pitch), the wrist link from L to the tip V, and at V the two jaws turned by their mean angle (yaw) and opened by
// their difference. The frames are those of kinematics::TrocarKinematics::instrumentFrames, so the view shows what the
// kinematics and the collision boxes use. The wrist's separator is named "wrist" (its first child places it at
// L), the jaws' "jaws" (its first child places it at V).
#include <Inventor/SbColor.h>

#include <array>

#include "aramis/kinematics/trocar.hpp"
#include "aramis/model/instrument_description.hpp"

class SoSeparator;
class SoTransform;

namespace aramis::view {

struct InstrumentViewStyle {
  SbColor shaft_color{0.80f, 0.82f, 0.85f};  // steel
  SbColor wrist_color{0.15f, 0.15f, 0.17f};
  SbColor housing_color{0.30f, 0.45f, 0.75f};  // the sterile adapter box on the flange
};

class SoInstrumentView {
 public:
  SoInstrumentView(const model::InstrumentDescription& instrument, const kinematics::Excentricity& excentricity,
                   const InstrumentViewStyle& style = {});
  ~SoInstrumentView();
  SoInstrumentView(const SoInstrumentView&) = delete;
  SoInstrumentView& operator=(const SoInstrumentView&) = delete;

  // Drawn in the flange frame; add it under SoRobotView::flangeGroup().
  SoSeparator* root() const { return root_; }
  // flange_T_instrument (the excentricity tilt).
  const kinematics::Transform& flangeTInstrument() const { return flange_T_instrument_; }
  // The instrument's joints (roll, wrist pitch, jaw yaw) and the jaws' opening (finger difference, rad).
  void setJoints(const kinematics::InstrumentJoints& joints, double opening_rad = 0.0);
  const kinematics::InstrumentJoints& joints() const { return joints_; }

 private:
  void buildWrist();

  kinematics::Transform flange_T_instrument_;
  kinematics::TrocarKinematics kinematics_;
  bool has_wrist_ = false;
  double wrist_length_mm_ = 0.0;
  float radius_ = 0.0f;
  kinematics::InstrumentJoints joints_;
  SoSeparator* root_;
  SoTransform* base_ = nullptr;
  SoTransform* wrist_ = nullptr;
  SoTransform* tip_ = nullptr;
  std::array<SoTransform*, 2> fingers_{};
};

}  // namespace aramis::view
