#include "aramis/teleop/camera_follow.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "aramis/model/config_error.hpp"
#include "aramis/model/instrument_description.hpp"
#include "aramis/model/json_reader.hpp"

namespace aramis::teleop {

namespace {
constexpr double kGoalAngleTol = kinematics::deg2rad(0.2);  // the goal counts as reached within these
constexpr double kGoalDepthTol_mm = 0.5;
}  // namespace

std::optional<double> cameraFieldOfViewDeg(const std::string& instrument_name_or_path) {
  const std::filesystem::path file = model::resolveModel("instruments", instrument_name_or_path);
  (void)model::InstrumentDescription::load(file);  // the format's checks, field_of_view included
  const model::JsonReader root = model::JsonReader::fromFile(file);
  if (!root.has("field_of_view")) return std::nullopt;
  return root.number("field_of_view");
}

CameraFollow::CameraFollow(const CameraSettings& settings, const kinematics::Vector3& port, double field_of_view_deg,
                           double min_depth_mm)
    : settings_(settings),
      port_(port),
      half_fov_(kinematics::deg2rad(0.5 * field_of_view_deg)),
      start_angle_(half_fov_ - kinematics::deg2rad(settings.follow_margin_deg)),
      stop_angle_(start_angle_ - kinematics::deg2rad(settings.follow_deadband_deg)),
      min_depth_mm_(min_depth_mm) {
  if (!(stop_angle_ > 0.0))
    throw std::invalid_argument("camera follow: follow_margin_deg + follow_deadband_deg (" +
                                std::to_string(settings.follow_margin_deg + settings.follow_deadband_deg) +
                                ") must be less than half the field of view (" +
                                std::to_string(0.5 * field_of_view_deg) + " deg)");
}

double CameraFollow::angleFromAxis(const kinematics::Transform& camera, const kinematics::Vector3& p) {
  const kinematics::Vector3 to = p - camera.translation();
  const double n = to.norm();
  if (n < 1e-9) return kinematics::kPi;
  return std::acos(std::clamp(camera.linear().col(0).normalized().dot(to / n), -1.0, 1.0));
}

double CameraFollow::worstAngle(const kinematics::Transform& camera,
                                const std::vector<kinematics::Vector3>& tips) const {
  double worst = 0.0;
  for (const kinematics::Vector3& t : tips) worst = std::max(worst, angleFromAxis(camera, t));
  return worst;
}

// Depth along `axis` from the port at which every tip lies within the stop angle, seen from the camera tip.
double CameraFollow::goalDepth(const kinematics::Vector3& mid, const kinematics::Vector3& axis,
                               const std::vector<kinematics::Vector3>& tips) const {
  double distance = settings_.follow_distance_mm;  // camera tip to the midpoint
  const double tan_stop = std::tan(stop_angle_);
  for (const kinematics::Vector3& t : tips) {
    const kinematics::Vector3 v = t - mid;
    const double along = v.dot(axis);
    const double across = (v - along * axis).norm();
    distance = std::max(distance, across / tan_stop - along);
  }
  return std::max(min_depth_mm_, (mid - port_).dot(axis) - distance);
}

kinematics::Transform CameraFollow::step(const kinematics::Transform& camera,
                                         const std::vector<kinematics::Vector3>& tips, double dt) {
  if (tips.empty()) return camera;
  const double worst = worstAngle(camera, tips);
  if (!following_ && worst > start_angle_) following_ = true;
  if (!following_) return camera;
  kinematics::Vector3 mid = kinematics::Vector3::Zero();
  for (const kinematics::Vector3& t : tips) mid += t;
  mid /= static_cast<double>(tips.size());
  const kinematics::Vector3 d = (camera.translation() - port_).normalized();
  const kinematics::Vector3 goal_d = (mid - port_).normalized();
  const double depth = (camera.translation() - port_).norm();
  const double goal_depth = goalDepth(mid, goal_d, tips);
  const double turn = std::acos(std::clamp(d.dot(goal_d), -1.0, 1.0));
  if (worst <= stop_angle_ || (turn < kGoalAngleTol && std::abs(goal_depth - depth) < kGoalDepthTol_mm)) {
    following_ = false;
    return camera;
  }
  // Turn about the port towards goal_d, at most the turn rate; move along the shaft at most the speed.
  const double turn_now = std::min(turn, kinematics::deg2rad(settings_.follow_turn_deg_s) * dt);
  kinematics::Vector3 d_next = d;
  if (turn > 1e-12) {
    kinematics::Vector3 about = d.cross(goal_d);
    if (about.norm() < 1e-12) about = d.unitOrthogonal();
    d_next = Eigen::AngleAxisd(turn_now, about.normalized()) * d;
  }
  const double max_move = settings_.follow_speed_mm_s * dt;
  const double depth_next = depth + std::clamp(goal_depth - depth, -max_move, max_move);
  kinematics::Transform next = camera;
  next.linear() = kinematics::Quaternion::FromTwoVectors(d, d_next).toRotationMatrix() * camera.linear();
  next.translation() = port_ + depth_next * d_next;
  return next;
}

}  // namespace aramis::teleop
