#include "aramis/trajectory/recorded_plan.hpp"

#include <cmath>
#include <string>

#include "aramis/trajectory/plan_checker.hpp"
#include "aramis/trajectory/planning_config.hpp"

namespace aramis::trajectory {

namespace {

KeyFrame keyFrame(const io::TrajectorySample& s) {
  KeyFrame k;
  k.t = s.t;
  k.pose.position_mm = s.position;
  k.pose.orientation = s.orientation.normalized();
  k.grip = s.grip;
  return k;
}

KeyFramePlan trackPlan(int track, const std::vector<io::TrajectorySample>& samples, double every_s) {
  const std::string where = "recording, track " + std::to_string(track);
  if (samples.size() < 2) throw std::invalid_argument(where + ": fewer than two samples");
  KeyFramePlan plan;
  plan.track = track;
  plan.interpolation = Interpolation::Linear;
  plan.mode = Mode::NonStop;
  plan.keyframes.push_back(keyFrame(samples.front()));
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const io::TrajectorySample& s = samples[i];
    if (!(s.t > samples[i - 1].t))
      throw std::invalid_argument(where + ", sample " + std::to_string(i + 1) + ": time does not increase");
    const bool grip_changes = s.grip != samples[i - 1].grip;
    const bool due = s.t - plan.keyframes.back().t >= every_s - 1e-9;
    if (grip_changes || due || i + 1 == samples.size()) plan.keyframes.push_back(keyFrame(s));
  }
  return plan;
}

}  // namespace

KeyFrameProgram keyFramesFromRecording(const io::Recording& recording, double every_s) {
  if (recording.empty()) throw std::invalid_argument("recording: no track");
  if (!(every_s > 0.0)) throw std::invalid_argument("recording: the key-frame spacing must be positive");
  KeyFrameProgram program;
  for (const auto& [track, samples] : recording.tracks) program.plans.push_back(trackPlan(track, samples, every_s));
  return program;
}

PlanCheck checkRecording(const model::SetUp& setup, const io::Recording& recording,
                         const collision::CollisionRules& rules) {
  PlanChecker checker(setup, PlanningConfig::loadNamed("default"), rules);
  return checker.check(keyFramesFromRecording(recording));
}

}  // namespace aramis::trajectory
