#pragma once
// A recorded or instantiated motion as a key-frame program (docs/trajectory.md "Execution"), so that
// a Teach-In replay of a demonstration and an instantiated skill go through the same checks (reach, joint and
// tip speed, collisions) and the same execution as a planned program (PlanChecker -> JointTrajectory ->
// control::TrajectoryPlayer): one linear non-stop plan per track, a key-frame every `every_s` of the
// recording's time and at every grip change (the step keeps its time), the last sample always. Between
// key-frames the tip moves on a straight line with slerp; for samples of a smooth path every 20 ms this stays
// within the sagitta of each chord (0.04 mm for a 5 mm radius at 60 mm/s; tests/trajectory/recorded_plan_test.cpp).
#include <stdexcept>

#include "aramis/collision/collision_model.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/trajectory/keyframe_plan.hpp"
#include "aramis/trajectory/plan_check.hpp"

namespace aramis::trajectory {

// Throws std::invalid_argument for an empty recording, a track with fewer than two samples or times that do
// not increase (naming the track and the sample).
KeyFrameProgram keyFramesFromRecording(const io::Recording& recording, double every_s = 0.02);

// keyFramesFromRecording through the planner's checks on `setup` (the default planning settings, models/planning/)
// with `rules` (a skill's allowed contacts): the one path by which a Teach-In replay and a skill's execution, from
// the command line and from the GUI, become a plan the robots may run. Throws as keyFramesFromRecording.
PlanCheck checkRecording(const model::SetUp& setup, const io::Recording& recording,
                         const collision::CollisionRules& rules = {});

}  // namespace aramis::trajectory
