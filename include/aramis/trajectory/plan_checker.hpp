#pragma once
// The checks every key-frame program passes before it may run (thesis 3.4.4): every sample through the
// track's ArmKinematics (trocar and robot IK, joint limits), the joint speed limits of the robot and instrument
// descriptions and the Cartesian tip speed limit of the planning settings, and the collision check of all tracks
// at every sample (SetUpCollisionModel; tracks without a plan stay at their home posture). A segment that is too
// fast gets the factor by which its duration must grow: found by replanning the track with its worst segment
// stretched until no segment is too fast, so that applying the suggestions does make the track pass.
#include "aramis/collision/collision_model.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/trajectory/keyframe_plan.hpp"
#include "aramis/trajectory/plan_check.hpp"
#include "aramis/trajectory/planning_config.hpp"

namespace aramis::trajectory {

class PlanChecker {
 public:
  // `rules`: what the collision pass tests (default: every pair; a skill's execution allows its contacts).
  PlanChecker(const model::SetUp& setup, const PlanningConfig& config, collision::CollisionRules rules = {});

  // The robot cycle of a program: the shortest controller cycle of the robots bearing its tracks.
  double robotCycle(const KeyFrameProgram& program) const;
  // cycle_s <= 0: the robot cycle. Throws ConfigError when a plan names a track the set-up lacks, or when
  // cycle_s is longer than the robot cycle (checks must see every set-point the controller gets).
  PlanCheck check(const KeyFrameProgram& program, double cycle_s = 0.0);

  const model::SetUp& setup() const { return setup_; }
  const PlanningConfig& config() const { return config_; }

 private:
  struct TrackPass;
  // IK of every sample, each seeded by the last solved one (the first by `seed`, default the home posture).
  TrackPass kinematicsPass(const KeyFramePlan& plan, const model::Track& track, const std::vector<double>& times,
                           const kinematics::ArmJoints* seed = nullptr) const;
  // Peak speed ratio per segment into verdicts[first .. first + segments).
  void speedPass(const model::Track& track, const TrackPass& pass, const std::vector<double>& times,
                 SegmentVerdict* verdicts) const;
  void collisionPass(PlanCheck& check);
  // The extra time of every too-fast segment of one track (verdicts[0 .. plan.segments())).
  void suggestTimes(const KeyFramePlan& plan, const model::Track& track, double start_s, double cycle_s,
                    SegmentVerdict* verdicts) const;
  // SegmentVerdict::induced for the segments of one track whose problem is a neighbour's doing.
  void markInduced(const KeyFramePlan& plan, const model::Track& track, const std::vector<double>& times,
                   const TrackPass& pass, SegmentVerdict* verdicts) const;
  // One segment between its own two key-frames, at rest at both, from the posture the plan has at its start.
  SegmentVerdict alone(const KeyFramePlan& plan, std::size_t segment, const model::Track& track,
                       const std::vector<double>& times, const TrackPass& pass) const;

  model::SetUp setup_;
  PlanningConfig config_;
  collision::SetUpCollisionModel collisions_;
};

}  // namespace aramis::trajectory
