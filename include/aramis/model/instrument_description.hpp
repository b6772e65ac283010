#pragma once
// An EndoWrist-like instrument as data (models/instruments/*.json,
// docs/formats/instrument.md). Geometry of thesis 3.3.1 and fig. 3.14.
#include <filesystem>
#include <optional>
#include <string>

#include "aramis/kinematics/trocar.hpp"

namespace aramis::model {

struct InstrumentDescription {
  std::string name;
  kinematics::InstrumentGeometry geometry;  // lengths, joint ranges, insertion bounds
  double shaft_diameter_mm = 8.0;
  bool has_wrist = true;  // an endoscope has none
  // A camera's (no wrist) full opening angle of its view cone about x_V, deg (`field_of_view`).
  std::optional<double> field_of_view_deg;
  // A stereo camera's distance between its two optics, mm (`stereo_baseline`, (0, 30]); none: mono.
  std::optional<double> stereo_baseline_mm;

  static InstrumentDescription load(const std::filesystem::path& file);
  static InstrumentDescription loadNamed(const std::string& name_or_path);
};

}  // namespace aramis::model
