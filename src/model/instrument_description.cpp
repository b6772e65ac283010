#include "aramis/model/instrument_description.hpp"

#include "aramis/model/json_reader.hpp"
#include "joint_limits_reader.hpp"

namespace aramis::model {

namespace {

// A length in mm, positive (or zero) and at most 2 m (docs/formats/instrument.md).
double positive(const JsonReader& root, const std::string& key, bool allow_zero = false) {
  const double v = root.numberIn(key, 0.0, 2000.0);
  if (v < 0.0 || (!allow_zero && v == 0.0))
    root.child(key).fail(allow_zero ? "must not be negative" : "must be positive");
  return v;
}

// A camera's view cone and stereo baseline (docs/formats/instrument.md): only on an instrument without a wrist.
void readCamera(const JsonReader& root, InstrumentDescription& d) {
  if (root.has("field_of_view")) {
    if (d.has_wrist) root.child("field_of_view").fail("only an instrument without a wrist (a camera) has a view");
    const double fov = root.number("field_of_view");
    if (!(fov > 0.0 && fov < 180.0)) root.child("field_of_view").fail("must lie in (0, 180) deg");
    d.field_of_view_deg = fov;
  }
  if (root.has("stereo_baseline")) {
    if (d.has_wrist) root.child("stereo_baseline").fail("only an instrument without a wrist (a camera) has optics");
    const double b = root.number("stereo_baseline");
    if (!(b > 0.0 && b <= 30.0)) root.child("stereo_baseline").fail("must lie in (0, 30] mm");
    d.stereo_baseline_mm = b;
  }
}

}  // namespace

InstrumentDescription InstrumentDescription::load(const std::filesystem::path& file) {
  const JsonReader root = JsonReader::fromFile(file);
  root.expectSchema("aramis.instrument/1");
  InstrumentDescription d;
  d.name = root.string("name");
  d.has_wrist = root.boolean("has_wrist", true);
  d.geometry.shaft_length_mm = positive(root, "shaft_length");
  d.geometry.wrist_length_mm = positive(root, "wrist_length", !d.has_wrist);
  d.geometry.has_wrist = d.has_wrist;
  d.shaft_diameter_mm = positive(root, "shaft_diameter");
  d.geometry.min_insertion_mm = positive(root, "min_insertion", true);
  d.geometry.min_outside_mm = positive(root, "min_outside", true);
  const JsonReader joints = root.child("joints");
  d.geometry.yaw = readJointLimits(joints.child("yaw"), !d.has_wrist);
  d.geometry.pitch = readJointLimits(joints.child("pitch"), !d.has_wrist);
  d.geometry.roll = readJointLimits(joints.child("roll"), false);
  readCamera(root, d);
  if (d.geometry.min_insertion_mm + d.geometry.min_outside_mm >= d.geometry.shaft_length_mm)
    root.fail("min_insertion + min_outside must be shorter than the shaft");
  return d;
}

InstrumentDescription InstrumentDescription::loadNamed(const std::string& name_or_path) {
  return load(resolveModel("instruments", name_or_path));
}

}  // namespace aramis::model
