#pragma once
// Importer of JIGSAWS kinematics files (76 columns, one row per frame, no time column)
// into format 1. Mapping (docs/skill.md): SLAVE_RIGHT -> track 1 (right, dominant),
// SLAVE_LEFT -> track 2 (left); positions m -> mm; the rotation matrix R11..R33
// (row-major) becomes the unit quaternion of frame V; the gripper angle (rad) becomes
// grip 1 (closed) or 0 (open), by default from each arm's own angle range over the trial
// with hysteresis, or below a fixed `grip_closed_below_rad`; forces 0 (not measured);
// t = row / rate_hz. Axes are kept as recorded (JIGSAWS' camera-registered frame) and
// optionally moved by `basis_T_jigsaws`.
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <vector>

#include "aramis/io/trajectory_csv.hpp"

namespace aramis::skill {

struct JigsawsOptions {
  double rate_hz = 30.0;
  // Range-relative grip (the default): with lo/hi the arm's smallest/largest angle over the
  // trial, the jaws count as closed once the angle falls below lo + close_fraction (hi - lo)
  // and as open again once it rises above lo + open_fraction (hi - lo). A jaw holding the
  // needle or the suture stops short of lo, so the closing level lies well above it.
  double grip_close_fraction = 0.25;
  double grip_open_fraction = 0.6;
  // Set: a fixed threshold instead, closed where the angle is below it (no hysteresis).
  std::optional<double> grip_closed_below_rad;
  bool include_masters = false;  // MASTER_RIGHT/LEFT as tracks 3/4 is not format-1 meaning; off
  Eigen::Isometry3d basis_T_jigsaws = Eigen::Isometry3d::Identity();  // applied after m -> mm
};

// Throws io::CsvError naming the file and line (or option) on malformed input.
io::Recording importJigsaws(const std::filesystem::path& file, const JigsawsOptions& options = {});

// The grip states (1 closed) of one arm's angle series under `options` (exposed for tests).
std::vector<int> jigsawsGrip(const std::vector<double>& angle_rad, const JigsawsOptions& options);

}  // namespace aramis::skill
