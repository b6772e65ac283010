#pragma once
// What the checks of thesis 3.4.4 found about a key-frame program, for the command line and the GUI: per
// segment of every planned track a verdict (reachable through trocar and robot IK within the joint limits,
// collision free, within the joint and tip speed limits, and if too fast how much more time it needs), and the
// sampled poses and joints for the preview.
#include <cstddef>
#include <string>
#include <vector>

#include "aramis/kinematics/arm_kinematics.hpp"
#include "aramis/trajectory/keyframe_trajectory.hpp"

namespace aramis::trajectory {

enum class Problem { None, Unreachable, Collision, TooFast };
const char* toString(Problem p);

struct SegmentVerdict {
  int track = 0;
  std::string track_name;   // "right"
  std::size_t segment = 0;  // between key-frame `segment` and `segment + 1`
  double t0 = 0.0, t1 = 0.0;

  // Reach: the first sample IK could not solve (trocar or robot, limits included).
  bool reachable = true;
  double unreachable_at_s = 0.0;
  std::string unreachable_reason;

  // Collision (SetUpCollisionModel, all tracks): the first colliding sample and its parts.
  bool collision_free = true;
  double collision_at_s = 0.0;
  std::string colliding_parts;  // "right.wrist / left.shaft"

  // Speed: the highest ratio of speed to limit over the segment and which limit it is.
  double peak_speed_ratio = 0.0;  // <= 1 within the limits
  double peak_at_s = 0.0;
  std::string peak_limit;    // "J2", "instrument yaw", "tip"
  double peak_speed = 0.0;   // deg/s for joints, mm/s for the tip
  double limit_speed = 0.0;  // same unit
  // The segment's duration must grow by this factor; with the extra times of all segments of the track applied
  // the track is within every speed limit. 1 (extra 0) for a segment that is only too fast because a neighbour
  // is too short (non-stop mode: the key-frame tangents are shared).
  double required_factor = 1.0;
  double extra_time_s = 0.0;  // = (required_factor - 1) * duration, in steps of 10 ms
  // false: the peak does not fall with more time (a joint jumps: singularity or posture change); the key-frames
  // must move instead.
  bool time_helps = true;
  // Non-stop spline plans: a key-frame's tangent comes from both segments beside it, so a segment whose own
  // key-frames move or turn too fast bends its neighbours too. A segment that is unreachable or too fast
  // (without help from more time) here but passes between its own key-frames alone (stop mode) while the
  // neighbour named here fails alone is that neighbour's doing: `induced` and the neighbour's index.
  bool induced = false;
  std::size_t induced_by = 0;

  bool tooFast() const { return peak_speed_ratio > 1.0; }
  Problem problem() const;  // the most serious one: unreachable, then collision, then speed
  bool ok() const { return problem() == Problem::None; }
  double duration() const { return t1 - t0; }
  // One line for the user: which segment, what is wrong and what to change (empty when ok).
  std::string message() const;
  std::string ownMessage() const;  // message() without the note on an induced problem
};

struct TrackSamples {
  int track = 0;
  bool planned = false;                       // false: the track stays at its home posture
  std::vector<PoseSample> poses;              // at PlanCheck::times (planned tracks only)
  std::vector<kinematics::ArmJoints> joints;  // at PlanCheck::times
  std::vector<unsigned char> solved;          // IK solved at that time (planned tracks)
};

struct PlanCheck {
  double cycle_s = 0.0;
  std::vector<double> times;             // common sample times of all tracks
  std::vector<TrackSamples> tracks;      // every track of the set-up, ascending id
  std::vector<SegmentVerdict> segments;  // every segment of every planned track, by track then segment

  bool ok() const;
  // The problems, one message per line, earliest first.
  std::vector<std::string> problems() const;
  const TrackSamples* track(int id) const;
  double duration() const { return times.empty() ? 0.0 : times.back() - times.front(); }
};

}  // namespace aramis::trajectory
