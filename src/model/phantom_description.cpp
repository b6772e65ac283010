#include "aramis/model/phantom_description.hpp"

#include <stdexcept>
#include <string>

#include "aramis/model/json_reader.hpp"

namespace aramis::model {

namespace {

// Positive and at most `hi` (docs/formats/phantom.md, the ranges).
double positive(const JsonReader& node, const std::string& key, double hi) {
  const double v = node.numberIn(key, 0.0, hi);
  if (v <= 0.0) node.child(key).fail("must be positive");
  return v;
}

kinematics::JointLimits parseLimits(const JsonReader& joint) {
  kinematics::JointLimits l;
  l.min_rad = kinematics::deg2rad(joint.numberIn("min", -360.0, 360.0));
  l.max_rad = kinematics::deg2rad(joint.numberIn("max", -360.0, 360.0));
  if (l.min_rad >= l.max_rad) joint.fail("min must be below max");
  return l;
}

}  // namespace

kinematics::PhantomGeometry loadPhantomGeometry(const std::filesystem::path& file) {
  const JsonReader root = JsonReader::fromFile(file);
  root.expectSchema("aramis.phantom/1");
  kinematics::PhantomGeometry g;
  const JsonReader lengths = root.child("lengths_mm");
  g.l1_mm = positive(lengths, "l1", 2000.0);
  g.l2_mm = positive(lengths, "l2", 2000.0);
  g.l3_mm = lengths.numberIn("l3", 0.0, 2000.0);
  const JsonReader joints = root.child("joints");
  if (joints.size() != kinematics::kPhantomArmDof) joints.fail("expected 3 joints (q1, q2, q3)");
  for (std::size_t i = 0; i < g.limits.size(); ++i) g.limits[i] = parseLimits(joints.element(i));
  g.upside_down = root.boolean("upside_down");
  g.max_force_n = positive(root, "max_force_n", 100.0);
  g.singularity_radius_mm = root.numberIn("singularity_radius_mm", 0.0, 1000.0);
  if (root.has("servo_rate_hz")) g.servo_rate_hz = root.numberIn("servo_rate_hz", 1.0, 10000.0);
  try {
    const kinematics::PhantomKinematics check(g);
  } catch (const std::invalid_argument& e) {
    root.fail(e.what());
  }
  return g;
}

}  // namespace aramis::model
