#include "aramis/trajectory/trajectory_executor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace aramis::trajectory {

JointTrajectory::JointTrajectory(const PlanCheck& check) : cycle_s_(check.cycle_s), times_(check.times) {
  if (!check.ok()) {
    std::string what = "the key-frame program did not pass its checks and cannot be executed:";
    for (const std::string& p : check.problems()) what += "\n  " + p;
    throw PlanRefused(what);
  }
  for (const TrackSamples& t : check.tracks) {
    if (!t.planned || t.track < 1 || t.track > kExecutorTracks) continue;
    const auto i = static_cast<std::size_t>(t.track - 1);
    joints_[i] = t.joints;
    grip_[i].reserve(t.poses.size());
    for (const PoseSample& p : t.poses) grip_[i].push_back(p.grip);
  }
}

bool JointTrajectory::setpoint(std::size_t cycle, Setpoints& out) const {
  if (cycle >= times_.size()) return false;
  out.t = times_[cycle];
  for (std::size_t i = 0; i < static_cast<std::size_t>(kExecutorTracks); ++i) {
    out.active[i] = !joints_[i].empty();
    if (!out.active[i]) continue;
    out.joints[i] = joints_[i][cycle];
    out.grip[i] = grip_[i][cycle];
  }
  return true;
}

kinematics::ArmJoints JointTrajectory::at(int track, double t) const {
  const std::vector<kinematics::ArmJoints>& q = joints(track);
  const std::size_t n = q.size();
  if (n == 1 || !(t > 0.0)) return q.front();
  if (t >= duration()) return q.back();
  // The samples lie every cycle_s from the first (sampleTimes; only the last step may be shorter).
  const double at_s = times_.front() + t;
  auto k = static_cast<std::size_t>(std::floor(t / cycle_s_));
  k = std::min(k, n - 2);
  while (k > 0 && times_[k] > at_s) --k;
  while (k + 2 < n && times_[k + 1] <= at_s) ++k;
  const double span = times_[k + 1] - times_[k];
  const double f = span > 0.0 ? std::clamp((at_s - times_[k]) / span, 0.0, 1.0) : 0.0;
  const kinematics::ArmJoints& a = q[k];
  const kinematics::ArmJoints& b = q[k + 1];
  kinematics::ArmJoints out;
  out.robot = a.robot + f * (b.robot - a.robot);
  out.instrument.yaw_rad = a.instrument.yaw_rad + f * (b.instrument.yaw_rad - a.instrument.yaw_rad);
  out.instrument.pitch_rad = a.instrument.pitch_rad + f * (b.instrument.pitch_rad - a.instrument.pitch_rad);
  out.instrument.roll_rad = a.instrument.roll_rad + f * (b.instrument.roll_rad - a.instrument.roll_rad);
  return out;
}

const std::vector<kinematics::ArmJoints>& JointTrajectory::joints(int track) const {
  static const std::vector<kinematics::ArmJoints> none;
  if (track < 1 || track > kExecutorTracks) return none;
  return joints_[static_cast<std::size_t>(track - 1)];
}

}  // namespace aramis::trajectory
