#include "demo_motion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace aramis::gui {

namespace {

constexpr double kAmplitudeMm = 18.0;
constexpr double kPeriodS = 8.0;

// Where each track works: the two hands either side of the situs centre, the
// assistant behind it, the camera 60 mm short of it on its port line.
kin::Vector3 workCenter(const Track& t, const kin::Vector3& situs) {
  switch (t.id) {
    case 1: return situs + kin::Vector3(25.0, 0.0, 0.0);
    case 2: return situs + kin::Vector3(-25.0, 0.0, 0.0);
    case 3: return situs + kin::Vector3(0.0, 0.0, -25.0);
    default: return situs + 60.0 * (t.port_mm - situs).normalized();
  }
}

}  // namespace

DemoMotion::DemoMotion(const SetUp& setup) {
  for (std::size_t i = 0; i < setup.tracks.size(); ++i) {
    const Track& t = setup.tracks[i];
    track_ids_.push_back(t.id);
    tracks_.push_back({t.kinematics(), t.port_mm, workCenter(t, setup.situs_center_mm), 1.3 * static_cast<double>(i),
                       kin::ArmJoints{t.home, {}}});
  }
  advanceTo(0.0);
}

kin::Transform DemoMotion::tipAt(const TrackMotion& t, double time_s) const {
  const double w = 2.0 * kin::kPi / kPeriodS;
  const double a = w * time_s + t.phase_rad;
  const kin::Vector3 tip = t.center + kAmplitudeMm * kin::Vector3(std::sin(a), 0.5 * std::sin(2.0 * a), std::cos(a));
  // Jaw axis on the port line, yaw axis kept horizontal.
  const kin::Vector3 x = (tip - t.port).normalized();
  const kin::Vector3 y = kin::Vector3::UnitY().cross(x).normalized();
  kin::Matrix3 r;
  r << x, y, x.cross(y);
  return kin::makeTransform(r, tip);
}

void DemoMotion::advanceTo(double time_s) {
  time_s_ = time_s;
  for (TrackMotion& t : tracks_) {
    const kin::ArmSolution s = t.arm.solve(tipAt(t, time_s), t.joints);
    if (s.ok) t.joints = s.joints;
  }
}

const DemoMotion::TrackMotion& DemoMotion::track(int track_id) const {
  const auto it = std::find(track_ids_.begin(), track_ids_.end(), track_id);
  if (it == track_ids_.end()) throw std::out_of_range("demo motion has no track " + std::to_string(track_id));
  return tracks_[static_cast<std::size_t>(it - track_ids_.begin())];
}

const kin::Joints& DemoMotion::joints(int track_id) const { return track(track_id).joints.robot; }

kin::Transform DemoMotion::tipPose(int track_id) const { return tipAt(track(track_id), time_s_); }

}  // namespace aramis::gui
