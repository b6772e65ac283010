#pragma once
// An EndoWrist-like instrument as data (models/instruments/*.json,
// docs/formats/instrument.md). Geometry of thesis 3.3.1 and fig. 3.14.
#include <filesystem>
#include <string>

#include "aramis/kinematics/dh_chain.hpp"

namespace aramis {

struct InstrumentDescription {
  std::string name;
  // Flange to the wrist joint L along the shaft (thesis l).
  double shaft_length_mm = 430.0;
  // Wrist joint L to the tip frame V (thesis w).
  double wrist_length_mm = 9.0;
  double shaft_diameter_mm = 8.0;
  // Instrument joints (thesis 3.3.4): yaw alpha_M about y_M (jaws), pitch beta_M
  // about z_M (wrist), roll gamma_M about the shaft x_M.
  kin::JointLimits yaw, pitch, roll;
  // Least insertion of the wrist joint beyond the port, mm (the wrist must not
  // sit in the port), and the least shaft length left outside the port.
  double min_insertion_mm = 5.0;
  double min_outside_mm = 20.0;
  // Whether the instrument has a wrist (an endoscope does not).
  bool has_wrist = true;

  static InstrumentDescription load(const std::filesystem::path& file);
  static InstrumentDescription loadNamed(const std::string& name_or_path);
};

}  // namespace aramis
