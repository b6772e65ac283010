#include "aramis/model/phantom_description.hpp"

#include <stdexcept>
#include <string>

#include "aramis/model/json_reader.hpp"

namespace aramis {

namespace {

double positive(const JsonReader& node, const std::string& key) {
  const double v = node.number(key);
  if (v <= 0.0) node.child(key).fail("must be positive");
  return v;
}

kin::JointLimits parseLimits(const JsonReader& joint) {
  kin::JointLimits l;
  l.min_rad = kin::deg2rad(joint.number("min"));
  l.max_rad = kin::deg2rad(joint.number("max"));
  if (l.min_rad >= l.max_rad) joint.fail("min must be below max");
  return l;
}

}  // namespace

kin::PhantomGeometry loadPhantomGeometry(const std::filesystem::path& file) {
  const JsonReader root = JsonReader::fromFile(file);
  root.expectSchema("aramis.phantom/1");
  kin::PhantomGeometry g;
  const JsonReader lengths = root.child("lengths_mm");
  g.l1_mm = positive(lengths, "l1");
  g.l2_mm = positive(lengths, "l2");
  g.l3_mm = lengths.number("l3");
  if (g.l3_mm < 0.0) lengths.child("l3").fail("must not be negative");
  const JsonReader joints = root.child("joints");
  if (joints.size() != kin::kPhantomArmDof) joints.fail("expected 3 joints (q1, q2, q3)");
  for (std::size_t i = 0; i < g.limits.size(); ++i) g.limits[i] = parseLimits(joints.element(i));
  g.upside_down = root.boolean("upside_down");
  g.max_force_n = positive(root, "max_force_n");
  g.singularity_radius_mm = root.number("singularity_radius_mm");
  if (g.singularity_radius_mm < 0.0) root.child("singularity_radius_mm").fail("must not be negative");
  if (root.has("servo_rate_hz")) g.servo_rate_hz = positive(root, "servo_rate_hz");
  try {
    const kin::PhantomKinematics check(g);
  } catch (const std::invalid_argument& e) {
    root.fail(e.what());
  }
  return g;
}

}  // namespace aramis
