#pragma once
// Helpers of the control suite: one track of the default set-up behind a Mitsubishi6SL link to a real
// aramis-simrobot process, a joint-space ramp as a trajectory::JointTrajectory, and a trace of what the controller
// reported per controller cycle (CCount) with the per-cycle joint steps computed from it.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "aramis/control/control_unit.hpp"
#include "aramis/hal/melfa/mitsubishi_6sl.hpp"
#include "aramis/trajectory/keyframe_trajectory.hpp"
#include "aramis/trajectory/trajectory_executor.hpp"
#include "hal_test_support.hpp"

namespace aramis::test {

// SCHED_OTHER: the tests check the exchange and the sampling, not scheduling (FIFO threads would starve the test's
// own threads on a shared 2-CPU machine).
inline control::ControlUnitOptions clockTestOptions(LogSink& sink) {
  control::ControlUnitOptions o;
  o.realtime = false;
  o.lock_memory = false;
  o.log = sink.fn();
  return o;
}

// One track moving one joint at constant speed from `from`, sampled every cycle_s (a checked plan's shape: a
// PlanCheck without segment problems, its samples made here directly in joint space).
inline std::shared_ptr<const trajectory::JointTrajectory> jointRamp(const model::SetUp& setup, int track,
                                                                    const kinematics::Joints& from, int joint,
                                                                    double speed_rad_s, double duration_s,
                                                                    double cycle_s) {
  trajectory::PlanCheck check;
  check.cycle_s = cycle_s;
  check.times = trajectory::sampleTimes(0.0, duration_s, cycle_s);
  for (const model::Track& t : setup.tracks) {
    trajectory::TrackSamples s;
    s.track = t.id;
    s.planned = t.id == track;
    if (s.planned) {
      for (const double time : check.times) {
        kinematics::ArmJoints q;
        q.robot = from;
        q.robot[joint] += speed_rad_s * time;
        s.joints.push_back(q);
        s.poses.emplace_back();
        s.solved.push_back(1);
      }
    }
    check.tracks.push_back(std::move(s));
  }
  return std::make_shared<const trajectory::JointTrajectory>(check);
}

inline std::vector<std::string> initialDegrees(const kinematics::Joints& q) {
  std::string deg;
  for (int j = 0; j < kinematics::kRobotDof; ++j)
    deg += (j ? "," : "") + std::to_string(q[j] * 180.0 / kinematics::kPi);
  return {"--initial-deg", deg};
}

// Track `track` of the default set-up on a simulated 7.11 ms controller, streaming; `start` is the posture the
// robot thread holds once it streams (the command it sends).
struct SimTrack {
  explicit SimTrack(int track_id = 1)
      : setup(model::SetUp::loadNamed("default")),
        track(track_id),
        sim(initialDegrees(setup.track(track_id).home)),
        unit(setup, clockTestOptions(sink)) {
    const model::Track& t = setup.track(track);
    auto link = connectedLink(t, sim, sink);
    cycle_s = std::chrono::duration<double>(link->controllerCycle()).count();
    unit.attachRobot(track, std::move(link));
    unit.start();
    if (!waitFor([&] { return unit.robot(track).controller_cycle >= 5; }, std::chrono::milliseconds(10000)))
      throw std::runtime_error("the simulated controller does not stream: " + sink.all());
    const control::RobotSample s = unit.robot(track);
    for (int j = 0; j < kinematics::kRobotDof; ++j) start[j] = s.commanded[static_cast<std::size_t>(j)];
  }
  ~SimTrack() { unit.stop(); }
  SimTrack(const SimTrack&) = delete;
  SimTrack& operator=(const SimTrack&) = delete;

  model::SetUp setup;
  int track;
  LogSink sink;
  Sim sim;
  control::ControlUnit unit;
  double cycle_s = 0.0;
  kinematics::Joints start = kinematics::Joints::Zero();
};

// Per-controller-cycle step figures: mean step (rad), the smallest and largest step over the mean.
struct StepFigures {
  std::size_t count = 0;
  double mean = 0.0, min_ratio = 0.0, max_ratio = 0.0;
  double p05_ratio = 0.0, p95_ratio = 0.0;  // 5th and 95th percentile of step / mean (less sensitive to load)
  double ripplePct() const { return 100.0 * std::max(max_ratio - 1.0, 1.0 - min_ratio); }
  void print(const char* what) const {
    std::printf("%s: %zu cycles, mean step %.5f deg, min/max ratio %.4f / %.4f (p05/p95 %.4f / %.4f), ripple %.3f %%\n",
                what, count, mean * 180.0 / kinematics::kPi, min_ratio, max_ratio, p05_ratio, p95_ratio, ripplePct());
  }
};

// What the controller reported, one entry per controller cycle seen (polled from another thread; cycles it missed
// leave gaps, which steps() skips).
class ControllerTrace {
 public:
  ControllerTrace(const control::ControlUnit& unit, int track) : thread_([this, &unit, track] { run(unit, track); }) {}
  ~ControllerTrace() { stop(); }
  ControllerTrace(const ControllerTrace&) = delete;
  ControllerTrace& operator=(const ControllerTrace&) = delete;
  void stop() {
    done_.store(true);
    if (thread_.joinable()) thread_.join();
  }

  // The joint's step per controller cycle while it is well inside [from, to] (10 % of the travel off each end):
  // the measured joints of reply k are the command of packet k - 1 (docs/protocols/melfa.md "The simulator"), so
  // two consecutive replies give one cycle's step. Left out: cycles around a reply the link counted lost or late or
  // the controller reported without a packet (TCount), and gaps in the trace.
  StepFigures steps(int joint, double from, double to) const {
    const double lo = std::min(from, to) + 0.1 * std::abs(to - from);
    const double hi = std::max(from, to) - 0.1 * std::abs(to - from);
    std::vector<double> d;
    for (std::size_t i = 2; i < entries_.size(); ++i) {
      const Entry& a = entries_[i - 2];
      const Entry& b = entries_[i - 1];
      const Entry& c = entries_[i];
      if (b.cycle != a.cycle + 1 || c.cycle != b.cycle + 1) continue;
      if (!(a.counters == b.counters && b.counters == c.counters)) continue;
      const double qb = b.measured[static_cast<std::size_t>(joint)];
      const double qc = c.measured[static_cast<std::size_t>(joint)];
      if (qb < lo || qb > hi || qc < lo || qc > hi) continue;
      d.push_back(qc - qb);
    }
    StepFigures f;
    f.count = d.size();
    if (d.empty()) return f;
    for (const double x : d) f.mean += x;
    f.mean /= static_cast<double>(d.size());
    const auto [mn, mx] = std::minmax_element(d.begin(), d.end());
    f.min_ratio = *mn / f.mean;
    f.max_ratio = *mx / f.mean;
    std::sort(d.begin(), d.end());
    f.p05_ratio = d[d.size() / 20] / f.mean;
    f.p95_ratio = d[d.size() - 1 - d.size() / 20] / f.mean;
    return f;
  }

 private:
  struct Entry {
    std::uint64_t cycle = 0;
    control::JointArray measured{};
    std::array<std::uint64_t, 3> counters{};  // lost, late, idle
  };
  void run(const control::ControlUnit& unit, int track) {
    std::uint64_t last = 0;
    while (!done_.load()) {
      const control::RobotSample s = unit.robot(track);
      if (s.controller_cycle != last) {
        last = s.controller_cycle;
        entries_.push_back({s.controller_cycle, s.measured, {s.lost, s.late, s.idle}});
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  std::vector<Entry> entries_;  // written by the thread until stop(), read after
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace aramis::test
