#pragma once
// Settings of the key-frame planner as data (models/planning/*.json, docs/formats/planning.md): the ramps of
// eq. 3.8 and the Cartesian tip speed limit. Joint speed limits are not here: they belong to the robot and
// instrument descriptions (joints[].max_speed).
#include <filesystem>
#include <string>

#include "aramis/trajectory/keyframe_trajectory.hpp"

namespace aramis::trajectory {

struct PlanningConfig {
  InterpolationSettings interpolation;
  double tip_speed_max_mm_s = 150.0;  // speed of frame V in the basis frame

  static PlanningConfig load(const std::filesystem::path& file);
  // "default" (models/planning/default.json) or a path.
  static PlanningConfig loadNamed(const std::string& name_or_path);
};

}  // namespace aramis::trajectory
