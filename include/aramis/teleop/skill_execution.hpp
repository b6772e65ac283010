#pragma once
// The learned skill run from the console (thesis 5.7.6, docs/teleop.md "The knot on a foot switch"): an
// instantiated skill as the session plays it, and the per-cycle executor that plays it.
//
// SkillPlan: per track the instantiated tip poses and grips every `cycle_s` from the skill's start, and the
// force-triggered releases: a force primitive (a pull whose end is the gripper opening) has the sample range it
// pulls over, the sample at which the plan itself opens (the latest moment: `elongation` beyond the learned end)
// and the learned force.
//
// SkillExecution plays a plan at the session rate (interpolating between the plan's samples). During a release's
// pull the track's gripper opens as soon as the measured force on its instrument reaches `release_fraction` times
// the learned force, not at the planned time; the track then holds where it opened until the pull's primitive
// ends, and from there it follows the plan with the offset between where it held and where the plan is faded out
// (minimum jerk at a mean speed of at most `blend_speed_mm_s`, over at least `blend_min_s`). Where the force is never
// reached, the plan opens at its latest moment (the safe bound) and the release reports it. No allocation per cycle.
#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aramis/kinematics/frame.hpp"

namespace aramis::teleop {

struct SkillRelease {
  std::size_t begin = 0;  // first sample of the pull
  std::size_t open = 0;   // the sample at which the plan opens (the fallback)
  std::size_t end = 0;    // last sample of the pull's primitive (the return to the learned end included)
  double force_n = 0.0;   // the learned force (the plan's expected force at its peak)
  std::string tasklet;    // "1.5"
};

struct SkillTrackPlan {
  int track = 0;
  std::vector<kinematics::Transform> tip;  // basis frame, per sample
  std::vector<double> grip;                // 0 open, 1 closed, per sample
  std::vector<SkillRelease> releases;
};

struct SkillPlan {
  std::string task;
  double cycle_s = 0.0;
  std::vector<SkillTrackPlan> tracks;
  // A wrist may touch another instrument while it runs (the instantiation allowed it: the thread round a jaw).
  bool instrument_contacts = false;
  std::size_t samples() const;   // the longest track's sample count
  double duration() const;       // (samples - 1) * cycle_s
  std::size_t releases() const;  // over all tracks
  const SkillTrackPlan* track(int id) const;
  // Throws std::invalid_argument: no tracks, a track without samples, sizes that differ, a release outside its
  // track, a cycle that is not positive.
  void validate() const;
};

struct SkillExecutionParams {
  double release_fraction = 1.0;  // open once |F| >= this x the learned force
  double blend_speed_mm_s = 10.0;
  double blend_min_s = 0.5;
};

// How a release went.
struct ReleaseOutcome {
  int track = 0;
  bool done = false;
  bool by_force = false;  // the measured force reached the threshold (else the plan opened at its latest moment)
  double at_s = 0.0;      // skill time of the opening
  double force_n = 0.0;   // the measured force magnitude then
};

class SkillExecution {
 public:
  inline static constexpr int kMaxTracks = 4;
  explicit SkillExecution(std::shared_ptr<const SkillPlan> plan, SkillExecutionParams params = {});

  // One cycle of `dt` seconds; `force_n` by track id - 1 (nullopt where not measured: only the plan opens).
  void step(double dt, const std::array<std::optional<kinematics::Vector3>, kMaxTracks>& force_n);
  // The commanded tip and grip of a plan track after the last step (its first sample before the first step).
  const kinematics::Transform& tip(int track) const;
  double grip(int track) const;
  bool done() const { return done_; }
  double time() const { return t_; }
  double progress() const;
  const SkillPlan& plan() const { return *plan_; }
  // One entry per release of the plan, in plan order.
  const std::vector<ReleaseOutcome>& releases() const { return outcomes_; }

 private:
  struct TrackRun {
    const SkillTrackPlan* plan = nullptr;
    std::size_t first_outcome = 0;  // its releases' entries in outcomes_
    kinematics::Transform tip = kinematics::Transform::Identity();
    double grip = 0.0;
    bool holding = false;  // opened by force: holds until hold_end
    std::size_t hold_end = 0, open_until = 0;
    kinematics::Vector3 hold_at = kinematics::Vector3::Zero();
    bool blending = false;  // the hold's offset fades out
    double blend_start_s = 0.0, blend_s = 0.0;
    kinematics::Vector3 offset = kinematics::Vector3::Zero();
  };
  void stepTrack(TrackRun& run, double u, const std::optional<kinematics::Vector3>& force);
  void checkReleases(TrackRun& run, std::size_t sample, const std::optional<kinematics::Vector3>& force);
  void command(TrackRun& run, std::size_t sample, double u);
  kinematics::Transform planAt(const SkillTrackPlan& p, double u) const;
  const TrackRun& runOf(int track) const;

  std::shared_ptr<const SkillPlan> plan_;
  SkillExecutionParams params_;
  std::vector<TrackRun> runs_;
  std::vector<ReleaseOutcome> outcomes_;
  double t_ = 0.0;
  bool done_ = false;
};

}  // namespace aramis::teleop
