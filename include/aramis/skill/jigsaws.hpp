#pragma once
// Importer of JIGSAWS kinematics files (76 columns, one row per frame, no time column)
// into format 1. Mapping (docs/skill.md): SLAVE_RIGHT -> track 1 (right, dominant),
// SLAVE_LEFT -> track 2 (left); positions m -> mm; the rotation matrix R11..R33
// (row-major) becomes the unit quaternion of frame V; the gripper angle (rad) becomes
// grip 1 (closed) below `grip_closed_below_rad`, else 0; forces 0 (not measured);
// t = row / rate_hz. Axes are kept as recorded (JIGSAWS' camera-registered frame) and
// optionally moved by `basis_T_jigsaws`.
#include <Eigen/Geometry>
#include <filesystem>

#include "aramis/io/trajectory_csv.hpp"

namespace aramis::skill {

struct JigsawsOptions {
  double rate_hz = 30.0;
  double grip_closed_below_rad = 0.0;
  bool include_masters = false;  // MASTER_RIGHT/LEFT as tracks 3/4 is not format-1 meaning; off
  Eigen::Isometry3d basis_T_jigsaws = Eigen::Isometry3d::Identity();  // applied after m -> mm
};

// Throws io::CsvError naming the file and line on malformed input.
io::Recording importJigsaws(const std::filesystem::path& file, const JigsawsOptions& options = {});

}  // namespace aramis::skill
