#pragma once
// Joint ranges as the model files write them: {"min": deg, "max": deg,
// "max_speed": deg/s}. Shared by the robot and instrument loaders.
#include "aramis/kinematics/dh_chain.hpp"
#include "aramis/model/json_reader.hpp"

namespace aramis::model {

// allow_fixed: min == max is accepted (a joint an instrument does not have).
inline kinematics::JointLimits readJointLimits(const JsonReader& j, bool allow_fixed = false) {
  kinematics::JointLimits l;
  l.min_rad = kinematics::deg2rad(j.numberIn("min", -720.0, 720.0));
  l.max_rad = kinematics::deg2rad(j.numberIn("max", -720.0, 720.0));
  l.max_speed_rad_s = kinematics::deg2rad(j.numberIn("max_speed", 0.0, 3600.0));
  if (l.min_rad > l.max_rad || (!allow_fixed && l.min_rad == l.max_rad)) j.fail("min must be below max");
  if (l.max_speed_rad_s <= 0.0) j.child("max_speed").fail("must be positive");
  return l;
}

}  // namespace aramis::model
