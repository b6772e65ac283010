#include "aramis/trajectory/plan_checker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace aramis::trajectory {

namespace {

constexpr double kFactorMargin = 1.01;  // each estimate of the stretch factor aims 1 % below the limit
constexpr int kMaxFactorRounds = 40;    // replanning rounds of suggestTimes
constexpr double kMaxStretch = 50.0;    // a segment that would need more than 51 times its duration is hopeless

// A number with a fixed count of decimals.
std::string fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

// The trocar solution's roll lies in (-pi, pi]; a roll joint with a wider range takes the 2 pi equivalent nearest
// the previous sample (the same tip pose), so that a motion through +-180 deg does not jump a full turn.
// False when the continuous roll would leave the joint's range (the solver's value is then a full turn away).
bool unwrapRoll(double& roll, double previous, const kinematics::JointLimits& limits) {
  const double turn = 2.0 * kinematics::kPi;
  const double nearest = roll + turn * std::round((previous - roll) / turn);
  if (limits.contains(nearest)) {
    roll = nearest;
    return true;
  }
  return std::abs(roll - previous) <= kinematics::kPi;
}

// An instrument without a wrist (the endoscope) looks along its shaft: its x_V must lie on the line from the
// port to the tip. Interpolated orientations between key-frames on that line leave it slightly; the minimal
// rotation that takes x_V back onto it keeps the roll about the view axis.
void alignWithPort(PoseSample& p, const kinematics::Vector3& port) {
  const kinematics::Vector3 axis = p.position_mm - port;
  if (axis.norm() < 1e-9) return;
  const kinematics::Vector3 x_v = p.orientation * kinematics::Vector3::UnitX();
  p.orientation = (kinematics::Quaternion::FromTwoVectors(x_v, axis.normalized()) * p.orientation).normalized();
}

}  // namespace

struct PlanChecker::TrackPass {
  KeyFrameTrajectory trajectory;
  std::vector<PoseSample> poses;
  std::vector<kinematics::ArmJoints> joints;
  std::vector<unsigned char> solved;
  // First IK failure per segment: sample index (or -1) and the stage's message.
  std::vector<std::ptrdiff_t> first_failure;
  std::vector<std::string> failure_reason;
};

const char* toString(Problem p) {
  switch (p) {
    case Problem::None: return "ok";
    case Problem::Unreachable: return "unreachable";
    case Problem::Collision: return "collision";
    case Problem::TooFast: return "too fast";
  }
  return "?";
}

Problem SegmentVerdict::problem() const {
  if (!reachable) return Problem::Unreachable;
  if (!collision_free) return Problem::Collision;
  if (tooFast()) return Problem::TooFast;
  return Problem::None;
}

std::string SegmentVerdict::message() const {
  std::string text = ownMessage();
  if (induced && !text.empty())
    text += "; alone between its own key-frames (at rest at both) it passes: the spline's tangents come from segment " +
            std::to_string(induced_by) + ".." + std::to_string(induced_by + 1) +
            ", which fails even alone, so change that one first";
  return text;
}

std::string SegmentVerdict::ownMessage() const {
  const std::string where = "track " + std::to_string(track) + " (" + track_name + ") segment " +
                            std::to_string(segment) + ".." + std::to_string(segment + 1) + " (" + fixed(t0, 3) +
                            " s to " + fixed(t1, 3) + " s)";
  switch (problem()) {
    case Problem::None: return {};
    case Problem::Unreachable:
      return where + ": unreachable at t = " + fixed(unreachable_at_s, 3) + " s (" + unreachable_reason +
             "); move key-frame " + std::to_string(segment) + " or " + std::to_string(segment + 1) +
             " nearer the situs or turn its jaws towards the port line";
    case Problem::Collision:
      return where + ": collision at t = " + fixed(collision_at_s, 3) + " s between " + colliding_parts +
             "; replan the segment (move key-frame " + std::to_string(segment + 1) +
             " or change the timing of the other track)";
    case Problem::TooFast: {
      const bool tip = peak_limit == "tip";
      if (!time_helps)
        return where + ": " + (tip ? std::string("the tip") : "joint " + peak_limit) + " would move at " +
               fixed(peak_speed, 1) + (tip ? " mm/s" : " deg/s") + " at t = " + fixed(peak_at_s, 3) + " s, " +
               fixed(100.0 * peak_speed_ratio, 0) + " % of its limit, and more time does not help (the arm passes" +
               " a singularity or changes its posture there); move key-frame " + std::to_string(segment) + " or " +
               std::to_string(segment + 1) + " or change its orientation";
      if (extra_time_s <= 0.0)
        return where + ": " + (tip ? std::string("the tip") : "joint " + peak_limit) + " would move at " +
               fixed(peak_speed, 1) + (tip ? " mm/s" : " deg/s") + " at t = " + fixed(peak_at_s, 3) + " s, " +
               fixed(100.0 * peak_speed_ratio, 0) + " % of its limit, because a neighbouring segment is too short: it" +
               " passes once the extra time suggested for that segment is given";
      const char* unit = tip ? "mm/s" : "deg/s";
      return where + ": " + (tip ? std::string("the tip") : "joint " + peak_limit) + " would move at " +
             fixed(peak_speed, 1) + " " + unit + " at t = " + fixed(peak_at_s, 3) + " s, " +
             fixed(100.0 * peak_speed_ratio, 0) + " % of its limit " + fixed(limit_speed, 1) + " " + unit +
             "; extend the time between key-frame " + std::to_string(segment) + " and " + std::to_string(segment + 1) +
             " by at least " + fixed(extra_time_s, 2) + " s (" + fixed(duration(), 3) + " s -> " +
             fixed(duration() + extra_time_s, 3) + " s, x" + fixed(required_factor, 2) + ")";
    }
  }
  return {};
}

bool PlanCheck::ok() const {
  return std::all_of(segments.begin(), segments.end(), [](const SegmentVerdict& v) { return v.ok(); });
}

std::vector<std::string> PlanCheck::problems() const {
  std::vector<const SegmentVerdict*> bad;
  for (const SegmentVerdict& v : segments)
    if (!v.ok()) bad.push_back(&v);
  const auto when = [](const SegmentVerdict* v) {
    switch (v->problem()) {
      case Problem::Unreachable: return v->unreachable_at_s;
      case Problem::Collision: return v->collision_at_s;
      default: return v->peak_at_s;
    }
  };
  // Earliest first, but a segment that is only too fast because of its neighbour after the others: the first
  // line is then always one that says what to change.
  const auto follower = [](const SegmentVerdict* v) {
    return v->induced || (v->problem() == Problem::TooFast && v->time_helps && v->extra_time_s <= 0.0);
  };
  std::stable_sort(bad.begin(), bad.end(), [&](auto* a, auto* b) {
    if (follower(a) != follower(b)) return !follower(a);
    return when(a) < when(b);
  });
  std::vector<std::string> out;
  out.reserve(bad.size());
  for (const SegmentVerdict* v : bad) out.push_back(v->message());
  return out;
}

const TrackSamples* PlanCheck::track(int id) const {
  for (const TrackSamples& t : tracks)
    if (t.track == id) return &t;
  return nullptr;
}

PlanChecker::PlanChecker(const model::SetUp& setup, const PlanningConfig& config, collision::CollisionRules rules)
    : setup_(setup), config_(config), collisions_(setup_, std::move(rules)) {}

double PlanChecker::robotCycle(const KeyFrameProgram& program) const {
  double cycle = 0.0;
  for (const KeyFramePlan& p : program.plans) {
    const double c = setup_.track(p.track).robot.controller_cycle_s;
    cycle = cycle == 0.0 ? c : std::min(cycle, c);
  }
  return cycle;
}

PlanChecker::TrackPass PlanChecker::kinematicsPass(const KeyFramePlan& plan, const model::Track& track,
                                                   const std::vector<double>& times,
                                                   const kinematics::ArmJoints* seed) const {
  TrackPass pass{KeyFrameTrajectory(plan, config_.interpolation), {}, {}, {}, {}, {}};
  const kinematics::ArmKinematics arm = track.kinematics();
  pass.poses.reserve(times.size());
  pass.joints.reserve(times.size());
  pass.solved.reserve(times.size());
  pass.first_failure.assign(plan.segments(), -1);
  pass.failure_reason.resize(plan.segments());
  kinematics::ArmJoints current = seed ? *seed : kinematics::ArmJoints{track.home, {}};
  for (std::size_t k = 0; k < times.size(); ++k) {
    pass.poses.push_back(pass.trajectory.at(times[k]));
    if (!track.instrument.has_wrist) alignWithPort(pass.poses.back(), track.port_mm);
    const PoseSample& p = pass.poses.back();
    kinematics::ArmSolution s = arm.solve(p.transform(), current);
    if (s.ok && k > 0 &&
        !unwrapRoll(s.joints.instrument.roll_rad, current.instrument.roll_rad, track.instrument.geometry.roll)) {
      s.ok = false;
      s.message = "instrument roll would turn past the end of its range [" +
                  fixed(kinematics::rad2deg(track.instrument.geometry.roll.min_rad), 0) + ", " +
                  fixed(kinematics::rad2deg(track.instrument.geometry.roll.max_rad), 0) + "] deg";
    }
    if (s.ok) current = s.joints;
    pass.joints.push_back(current);
    pass.solved.push_back(s.ok ? 1 : 0);
    if (!s.ok && pass.first_failure[p.segment] < 0) {
      pass.first_failure[p.segment] = static_cast<std::ptrdiff_t>(k);
      pass.failure_reason[p.segment] = s.message;
    }
  }
  return pass;
}

void PlanChecker::speedPass(const model::Track& track, const TrackPass& pass, const std::vector<double>& times,
                            SegmentVerdict* verdicts) const {
  const kinematics::DhChain& chain = track.robot.chain;
  const kinematics::InstrumentGeometry& ig = track.instrument.geometry;
  const auto consider = [&](SegmentVerdict& v, double speed, double limit, const std::string& name, double t,
                            double unit) {
    const double ratio = speed / limit;
    if (ratio <= v.peak_speed_ratio) return;
    v.peak_speed_ratio = ratio;
    v.peak_at_s = t;
    v.peak_limit = name;
    v.peak_speed = speed * unit;
    v.limit_speed = limit * unit;
  };
  const double deg = kinematics::rad2deg(1.0);
  for (std::size_t k = 0; k + 1 < times.size(); ++k) {
    if (!pass.solved[k] || !pass.solved[k + 1]) continue;
    const double dt = times[k + 1] - times[k];
    const double mid = 0.5 * (times[k] + times[k + 1]);
    if (mid < pass.trajectory.startTime() || mid > pass.trajectory.endTime()) continue;
    SegmentVerdict& v = verdicts[pass.trajectory.segmentAt(mid)];
    const kinematics::ArmJoints& a = pass.joints[k];
    const kinematics::ArmJoints& b = pass.joints[k + 1];
    for (int j = 0; j < kinematics::kRobotDof; ++j)
      consider(v, std::abs(b.robot[j] - a.robot[j]) / dt, chain.limits(j).max_speed_rad_s, track.robot.joint_names[j],
               mid, deg);
    if (track.instrument.has_wrist) {
      consider(v, std::abs(b.instrument.yaw_rad - a.instrument.yaw_rad) / dt, ig.yaw.max_speed_rad_s, "instrument yaw",
               mid, deg);
      consider(v, std::abs(b.instrument.pitch_rad - a.instrument.pitch_rad) / dt, ig.pitch.max_speed_rad_s,
               "instrument pitch", mid, deg);
    }
    consider(v, std::abs(b.instrument.roll_rad - a.instrument.roll_rad) / dt, ig.roll.max_speed_rad_s,
             "instrument roll", mid, deg);
    consider(v, (pass.poses[k + 1].position_mm - pass.poses[k].position_mm).norm() / dt, config_.tip_speed_max_mm_s,
             "tip", mid, 1.0);
  }
}

void PlanChecker::collisionPass(PlanCheck& check) {
  collision::TrackJoints joints = collisions_.homeJoints();
  collision::CollisionReport report;
  // Index of each track's first verdict (segments are stored by track).
  std::array<std::ptrdiff_t, collision::kMaxTracks> first{-1, -1, -1, -1};
  for (std::size_t i = 0; i < check.segments.size(); ++i) {
    const int id = check.segments[i].track;
    if (first[static_cast<std::size_t>(id - 1)] < 0)
      first[static_cast<std::size_t>(id - 1)] = static_cast<std::ptrdiff_t>(i);
  }
  std::array<std::ptrdiff_t, collision::kMaxTracks> track_index{-1, -1, -1, -1};
  for (std::size_t i = 0; i < check.tracks.size(); ++i)
    if (check.tracks[i].planned)
      track_index[static_cast<std::size_t>(check.tracks[i].track - 1)] = static_cast<std::ptrdiff_t>(i);
  for (std::size_t k = 0; k < check.times.size(); ++k) {
    for (const TrackSamples& t : check.tracks)
      if (t.planned) joints[static_cast<std::size_t>(t.track - 1)] = t.joints[k];
    collisions_.check(joints, report);
    if (!report.collision()) continue;
    for (const collision::PartPair& pair : report.pairs) {
      const std::string parts = collisions_.partName(pair.a) + " / " + collisions_.partName(pair.b);
      for (const int id : {pair.a.track, pair.b.track}) {
        if (id < 1 || first[static_cast<std::size_t>(id - 1)] < 0 || track_index[static_cast<std::size_t>(id - 1)] < 0)
          continue;
        const TrackSamples& ts = check.tracks[static_cast<std::size_t>(track_index[static_cast<std::size_t>(id - 1)])];
        SegmentVerdict& v =
            check.segments[static_cast<std::size_t>(first[static_cast<std::size_t>(id - 1)]) + ts.poses[k].segment];
        if (!v.collision_free) continue;
        v.collision_free = false;
        v.collision_at_s = check.times[k];
        v.colliding_parts = parts;
      }
    }
  }
}

void PlanChecker::suggestTimes(const KeyFramePlan& plan, const model::Track& track, double start_s, double cycle_s,
                               SegmentVerdict* verdicts) const {
  // Replan with the worst too-fast segment stretched by its ratio (and 1 %), until no segment is too fast. One
  // segment at a time, worst first: in non-stop mode a key-frame's tangent depends on both segments beside it,
  // so the speed that a too-short segment causes near its ends shows up in its neighbours too, and stretching
  // the worst one first keeps the neighbours' suggestions small. In stop mode the segments are independent and
  // every segment needs exactly one round. A segment whose peak does not fall with more time (a joint that
  // jumps: the arm passes a singularity or changes its branch) is marked so and left as it is.
  const std::size_t n = plan.segments();
  KeyFramePlan stretched = plan;
  std::vector<double> extra(n, 0.0);
  std::vector<unsigned char> hopeless(n, 0);
  std::vector<SegmentVerdict> v(verdicts, verdicts + n);
  for (int round = 0; round < kMaxFactorRounds; ++round) {
    std::size_t worst = n;
    for (std::size_t i = 0; i < n; ++i)
      if (!hopeless[i] && v[i].reachable && v[i].tooFast() &&
          (worst == n || v[i].peak_speed_ratio > v[worst].peak_speed_ratio))
        worst = i;
    if (worst == n) break;
    const double duration = stretched.keyframes[worst + 1].t - stretched.keyframes[worst].t;
    const double more = std::ceil((v[worst].peak_speed_ratio * kFactorMargin - 1.0) * duration * 100.0) / 100.0;
    if (extra[worst] + more > kMaxStretch * verdicts[worst].duration()) {
      hopeless[worst] = 1;
      continue;
    }
    KeyFramePlan trial = stretched;
    trial.stretchSegment(worst, more);
    const std::vector<double> times = sampleTimes(std::min(start_s, trial.startTime()), trial.endTime(), cycle_s);
    const TrackPass pass = kinematicsPass(trial, track, times);
    std::vector<SegmentVerdict> w(n);
    for (std::size_t i = 0; i < n; ++i) w[i].reachable = pass.first_failure[i] < 0;
    speedPass(track, pass, times, w.data());
    // Speeds scale with 1 / factor when time helps; a jump keeps its ratio. Hopeless: still too fast and less
    // than a third of the expected drop.
    const double old_ratio = v[worst].peak_speed_ratio, new_ratio = w[worst].peak_speed_ratio;
    const double expected_drop = old_ratio * (1.0 - duration / (duration + more));
    if (new_ratio > 1.0 && old_ratio - new_ratio < expected_drop / 3.0) {
      hopeless[worst] = 1;
      continue;
    }
    stretched = std::move(trial);
    extra[worst] += more;
    v = std::move(w);
    // The neighbours share this segment's key-frame tangents: give them another chance.
    if (worst > 0) hopeless[worst - 1] = 0;
    if (worst + 1 < n) hopeless[worst + 1] = 0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    verdicts[i].time_helps = !hopeless[i];
    verdicts[i].extra_time_s = hopeless[i] ? 0.0 : extra[i];
    verdicts[i].required_factor = (verdicts[i].duration() + verdicts[i].extra_time_s) / verdicts[i].duration();
  }
}

SegmentVerdict PlanChecker::alone(const KeyFramePlan& plan, std::size_t segment, const model::Track& track,
                                  const std::vector<double>& times, const TrackPass& pass) const {
  KeyFramePlan own = plan;
  own.mode = Mode::Stop;
  own.keyframes = {plan.keyframes[segment], plan.keyframes[segment + 1]};
  std::vector<double> inside;
  std::size_t first = times.size();
  for (std::size_t k = 0; k < times.size(); ++k)
    if (times[k] >= own.startTime() - 1e-12 && times[k] <= own.endTime() + 1e-12) {
      if (first == times.size()) first = k;
      inside.push_back(times[k]);
    }
  SegmentVerdict v;
  if (inside.size() < 2) return v;
  // The posture the plan holds just before the segment: the IK branch the segment really starts on.
  const kinematics::ArmJoints* seed = first > 0 ? &pass.joints[first - 1] : nullptr;
  const TrackPass own_pass = kinematicsPass(own, track, inside, seed);
  v.reachable = own_pass.first_failure[0] < 0;
  speedPass(track, own_pass, inside, &v);
  return v;
}

void PlanChecker::markInduced(const KeyFramePlan& plan, const model::Track& track, const std::vector<double>& times,
                              const TrackPass& pass, SegmentVerdict* verdicts) const {
  const std::size_t n = plan.segments();
  if (plan.interpolation != Interpolation::Spline || plan.mode != Mode::NonStop || n < 2) return;
  const auto ownFault = [](const SegmentVerdict& v) { return !v.reachable || (v.tooFast() && !v.time_helps); };
  std::vector<std::optional<SegmentVerdict>> single(n);
  const auto by_itself = [&](std::size_t i) -> const SegmentVerdict& {
    if (!single[i]) single[i] = alone(plan, i, track, times, pass);
    return *single[i];
  };
  // Alone a segment rests at both key-frames, so it is slower than in the plan: a joint that jumps (3x its
  // limit) is its own fault, mere speed is not.
  const auto failsAlone = [&](std::size_t i) {
    const SegmentVerdict& w = by_itself(i);
    return !w.reachable || w.peak_speed_ratio > 3.0;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!ownFault(verdicts[i])) continue;
    const SegmentVerdict& w = by_itself(i);
    if (!w.reachable || w.peak_speed_ratio > 1.0) continue;
    std::size_t culprit = n;
    for (const std::size_t j : {i - 1, i + 1})  // i - 1 wraps past n for i == 0
      if (j < n && failsAlone(j) &&
          (culprit == n || by_itself(j).peak_speed_ratio > by_itself(culprit).peak_speed_ratio))
        culprit = j;
    if (culprit == n) continue;
    verdicts[i].induced = true;
    verdicts[i].induced_by = culprit;
  }
}

PlanCheck PlanChecker::check(const KeyFrameProgram& program, double cycle_s) {
  if (program.plans.empty()) throw model::ConfigError("key-frame program: no plan");
  const double robot_cycle = robotCycle(program);
  if (cycle_s <= 0.0) cycle_s = robot_cycle;
  if (cycle_s > robot_cycle * (1.0 + 1e-9))
    throw model::ConfigError("cycle " + fixed(cycle_s * 1000.0, 3) + " ms is longer than the robot cycle " +
                             fixed(robot_cycle * 1000.0, 3) + " ms: the checks must see every set-point");
  if (!(program.endTime() - program.startTime() <= kMaxPlanSpan))
    throw model::ConfigError("key-frame program spans " + fixed(program.endTime() - program.startTime(), 3) +
                             " s from its first to its last key-frame; at most " + fixed(kMaxPlanSpan, 0) + " s");
  PlanCheck out;
  out.cycle_s = cycle_s;
  out.times = sampleTimes(program.startTime(), program.endTime(), cycle_s);
  std::vector<std::size_t> sorted(program.plans.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) sorted[i] = i;
  std::sort(sorted.begin(), sorted.end(),
            [&](std::size_t a, std::size_t b) { return program.plans[a].track < program.plans[b].track; });
  for (const std::size_t pi : sorted) {
    const KeyFramePlan& plan = program.plans[pi];
    const model::Track& track = setup_.track(plan.track);
    TrackPass pass = kinematicsPass(plan, track, out.times);
    const std::size_t first = out.segments.size();
    for (std::size_t s = 0; s < plan.segments(); ++s) {
      SegmentVerdict v;
      v.track = plan.track;
      v.track_name = track.name;
      v.segment = s;
      v.t0 = plan.keyframes[s].t;
      v.t1 = plan.keyframes[s + 1].t;
      if (pass.first_failure[s] >= 0) {
        v.reachable = false;
        v.unreachable_at_s = out.times[static_cast<std::size_t>(pass.first_failure[s])];
        v.unreachable_reason = pass.failure_reason[s];
      }
      out.segments.push_back(v);
    }
    speedPass(track, pass, out.times, out.segments.data() + first);
    suggestTimes(plan, track, program.startTime(), cycle_s, out.segments.data() + first);
    markInduced(plan, track, out.times, pass, out.segments.data() + first);
    TrackSamples ts;
    ts.track = plan.track;
    ts.planned = true;
    ts.poses = std::move(pass.poses);
    ts.joints = std::move(pass.joints);
    ts.solved = std::move(pass.solved);
    out.tracks.push_back(std::move(ts));
  }
  for (const model::Track& t : setup_.tracks) {
    if (program.plan(t.id)) continue;
    TrackSamples ts;
    ts.track = t.id;
    ts.joints.assign(out.times.size(), kinematics::ArmJoints{t.home, {}});
    out.tracks.push_back(std::move(ts));
  }
  std::sort(out.tracks.begin(), out.tracks.end(), [](const auto& a, const auto& b) { return a.track < b.track; });
  collisionPass(out);
  return out;
}

}  // namespace aramis::trajectory
