#pragma once
// An EndoWrist-like instrument as data (models/instruments/*.json,
// docs/formats/instrument.md). Geometry of thesis 3.3.1 and fig. 3.14.
#include <filesystem>
#include <string>

#include "aramis/kinematics/trocar.hpp"

namespace aramis {

struct InstrumentDescription {
  std::string name;
  kin::InstrumentGeometry geometry;  // lengths, joint ranges, insertion bounds
  double shaft_diameter_mm = 8.0;
  bool has_wrist = true;  // an endoscope has none

  static InstrumentDescription load(const std::filesystem::path& file);
  static InstrumentDescription loadNamed(const std::string& name_or_path);
};

}  // namespace aramis
