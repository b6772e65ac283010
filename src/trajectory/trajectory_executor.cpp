#include "aramis/trajectory/trajectory_executor.hpp"

#include <string>

namespace aramis::traj {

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

const std::vector<kin::ArmJoints>& JointTrajectory::joints(int track) const {
  static const std::vector<kin::ArmJoints> none;
  if (track < 1 || track > kExecutorTracks) return none;
  return joints_[static_cast<std::size_t>(track - 1)];
}

}  // namespace aramis::traj
