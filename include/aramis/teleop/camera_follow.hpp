#pragma once
// Camera follow (thesis 3.4.1, program mode "follow"; docs/teleop.md "Camera follow"): the rule that moves a
// straight endoscope through its port so that the driven instrument tips stay inside its view cone.
//
// The endoscope's view axis x_V lies on the line from the port to its tip, so the camera has a direction d
// (unit, from the port) and a depth s (its tip at port + s d). Each cycle:
//   - every tip's angle from the view axis (seen from the camera tip) is measured;
//   - the camera starts following when a tip comes within `follow_margin_deg` of the cone's edge (half the
//     field of view) and stops once every tip lies `follow_deadband_deg` further inside (or the goal is
//     reached): in between it holds still, so tremor and small motions do not make it chase;
//   - while following it steers towards the goal: d* through the tips' midpoint, and the depth at which every
//     tip lies within the stop angle (never nearer than `follow_distance_mm` to the midpoint, never less deep
//     than the instrument's least insertion), turning at most `follow_turn_deg_s` and moving along the shaft at
//     most `follow_speed_mm_s`.
// Pure geometry, no kinematics: the caller solves the returned pose (trocar + robot IK).
#include <optional>
#include <string>
#include <vector>

#include "aramis/kinematics/frame.hpp"
#include "aramis/teleop/program.hpp"

namespace aramis::teleop {

// The `field_of_view` (full angle, deg) of an instrument file (models/instruments, docs/formats/instrument.md),
// nullopt when it has none; the file is checked as InstrumentDescription::load checks it (ConfigError).
std::optional<double> cameraFieldOfViewDeg(const std::string& instrument_name_or_path);

class CameraFollow {
 public:
  // Throws std::invalid_argument when margin + dead band leave no room inside half the field of view.
  CameraFollow(const CameraSettings& settings, const kinematics::Vector3& port, double field_of_view_deg,
               double min_depth_mm);

  // The camera tip for the next cycle of `dt` s; `camera` is the camera tip now (x_V along the port line).
  kinematics::Transform step(const kinematics::Transform& camera, const std::vector<kinematics::Vector3>& tips,
                             double dt);
  bool following() const { return following_; }
  double halfFieldOfViewRad() const { return half_fov_; }

  // Angle of point p from the view axis x_V of the camera tip frame, seen from the camera tip (rad).
  static double angleFromAxis(const kinematics::Transform& camera, const kinematics::Vector3& p);

 private:
  double worstAngle(const kinematics::Transform& camera, const std::vector<kinematics::Vector3>& tips) const;
  double goalDepth(const kinematics::Vector3& mid, const kinematics::Vector3& axis,
                   const std::vector<kinematics::Vector3>& tips) const;

  CameraSettings settings_;
  kinematics::Vector3 port_;
  double half_fov_ = 0.0, start_angle_ = 0.0, stop_angle_ = 0.0, min_depth_mm_ = 0.0;
  bool following_ = false;
};

}  // namespace aramis::teleop
