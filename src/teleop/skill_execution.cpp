#include "aramis/teleop/skill_execution.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace aramis::teleop {

namespace {

double blendProgress(double s) {
  const double c = std::clamp(s, 0.0, 1.0);
  return c * c * c * (10.0 - 15.0 * c + 6.0 * c * c);
}

std::string planTrackName(int id) { return "skill plan: track " + std::to_string(id); }

void validateTrack(const SkillTrackPlan& t, std::size_t samples) {
  if (t.tip.empty()) throw std::invalid_argument(planTrackName(t.track) + " has no samples");
  if (t.grip.size() != t.tip.size())
    throw std::invalid_argument(planTrackName(t.track) + ": " + std::to_string(t.tip.size()) + " poses but " +
                                std::to_string(t.grip.size()) + " grips");
  if (t.tip.size() != samples) throw std::invalid_argument(planTrackName(t.track) + ": the tracks differ in length");
  for (const SkillRelease& r : t.releases)
    if (!(r.begin <= r.open && r.open <= r.end && r.end < samples) || !(r.force_n >= 0.0))
      throw std::invalid_argument(planTrackName(t.track) + ": release " + r.tasklet + " lies outside its samples");
}

}  // namespace

std::size_t SkillPlan::samples() const {
  std::size_t n = 0;
  for (const SkillTrackPlan& t : tracks) n = std::max(n, t.tip.size());
  return n;
}

double SkillPlan::duration() const {
  const std::size_t n = samples();
  return n > 0 ? static_cast<double>(n - 1) * cycle_s : 0.0;
}

std::size_t SkillPlan::releases() const {
  std::size_t n = 0;
  for (const SkillTrackPlan& t : tracks) n += t.releases.size();
  return n;
}

const SkillTrackPlan* SkillPlan::track(int id) const {
  for (const SkillTrackPlan& t : tracks)
    if (t.track == id) return &t;
  return nullptr;
}

void SkillPlan::validate() const {
  if (tracks.empty()) throw std::invalid_argument("skill plan: no tracks");
  if (!(cycle_s > 0.0) || !std::isfinite(cycle_s))
    throw std::invalid_argument("skill plan: the cycle must be positive");
  for (const SkillTrackPlan& t : tracks) {
    if (t.track < 1 || t.track > SkillExecution::kMaxTracks)
      throw std::invalid_argument(planTrackName(t.track) + " is not a track id (1-4)");
    validateTrack(t, samples());
  }
}

SkillExecution::SkillExecution(std::shared_ptr<const SkillPlan> plan, SkillExecutionParams params)
    : plan_(std::move(plan)), params_(params) {
  if (!plan_) throw std::invalid_argument("skill execution: no plan");
  plan_->validate();
  for (const SkillTrackPlan& p : plan_->tracks) {
    TrackRun run;
    run.plan = &p;
    run.first_outcome = outcomes_.size();
    run.tip = p.tip.front();
    run.grip = p.grip.front();
    runs_.push_back(run);
    for (std::size_t i = 0; i < p.releases.size(); ++i) outcomes_.push_back({p.track, false, false, 0.0, 0.0});
  }
}

const SkillExecution::TrackRun& SkillExecution::runOf(int track) const {
  for (const TrackRun& r : runs_)
    if (r.plan->track == track) return r;
  throw std::out_of_range("skill execution: track " + std::to_string(track) + " is not in the plan");
}

const kinematics::Transform& SkillExecution::tip(int track) const { return runOf(track).tip; }
double SkillExecution::grip(int track) const { return runOf(track).grip; }

double SkillExecution::progress() const {
  const double d = plan_->duration();
  return d > 0.0 ? std::clamp(t_ / d, 0.0, 1.0) : 1.0;
}

// The plan between its samples: positions linear, orientations slerped (u in samples, clamped to the plan).
kinematics::Transform SkillExecution::planAt(const SkillTrackPlan& p, double u) const {
  const double last = static_cast<double>(p.tip.size() - 1);
  const double c = std::clamp(u, 0.0, last);
  const auto i = static_cast<std::size_t>(std::floor(c));
  if (i + 1 >= p.tip.size()) return p.tip.back();
  const double s = c - static_cast<double>(i);
  const kinematics::Transform& a = p.tip[i];
  const kinematics::Transform& b = p.tip[i + 1];
  kinematics::Transform out = kinematics::Transform::Identity();
  out.translation() = (1.0 - s) * a.translation() + s * b.translation();
  out.linear() = kinematics::Quaternion(a.linear()).slerp(s, kinematics::Quaternion(b.linear())).toRotationMatrix();
  return out;
}

void SkillExecution::step(double dt, const std::array<std::optional<kinematics::Vector3>, kMaxTracks>& force_n) {
  if (done_) return;
  t_ += std::max(0.0, dt);
  const double u = t_ / plan_->cycle_s;
  bool all_done = u >= static_cast<double>(plan_->samples() - 1);
  for (TrackRun& run : runs_) {
    stepTrack(run, u, force_n[static_cast<std::size_t>(run.plan->track - 1)]);
    all_done = all_done && !run.holding && !run.blending;
  }
  done_ = all_done;
}

void SkillExecution::stepTrack(TrackRun& run, double u, const std::optional<kinematics::Vector3>& force) {
  const double last = static_cast<double>(run.plan->tip.size() - 1);
  const auto sample = static_cast<std::size_t>(std::floor(std::clamp(u, 0.0, last)));
  checkReleases(run, sample, force);
  command(run, sample, u);
}

// A pull opens on the measured force, or where the plan opens at the latest.
void SkillExecution::checkReleases(TrackRun& run, std::size_t sample, const std::optional<kinematics::Vector3>& force) {
  const std::vector<SkillRelease>& releases = run.plan->releases;
  for (std::size_t i = 0; i < releases.size(); ++i) {
    ReleaseOutcome& o = outcomes_[run.first_outcome + i];
    const SkillRelease& r = releases[i];
    if (o.done || sample < r.begin) continue;
    const double measured = force ? force->norm() : 0.0;
    if (sample < r.open) {
      if (!force || !(r.force_n > 0.0) || measured < params_.release_fraction * r.force_n) continue;
      o = {run.plan->track, true, true, t_, measured};
      run.holding = true;
      run.blending = false;
      run.hold_at = run.tip.translation();
      run.hold_end = r.end;
      run.open_until = r.open;
      continue;
    }
    o = {run.plan->track, true, false, static_cast<double>(r.open) * plan_->cycle_s, measured};
  }
}

void SkillExecution::command(TrackRun& run, std::size_t sample, double u) {
  const kinematics::Transform planned = planAt(*run.plan, u);
  run.tip = planned;
  run.grip = run.plan->grip[sample];
  if (sample < run.open_until) run.grip = 0.0;  // opened by force before the plan opens
  if (run.holding && sample >= run.hold_end) {
    run.holding = false;
    run.blending = true;
    run.blend_start_s = t_;
    run.offset = run.hold_at - planned.translation();
    run.blend_s = std::max(params_.blend_min_s, run.offset.norm() / std::max(params_.blend_speed_mm_s, 1e-9));
  }
  if (run.holding) {
    run.tip.translation() = run.hold_at;
    return;
  }
  if (!run.blending) return;
  const double s = blendProgress((t_ - run.blend_start_s) / run.blend_s);
  run.tip.translation() += (1.0 - s) * run.offset;
  if (s >= 1.0) run.blending = false;
}

}  // namespace aramis::teleop
