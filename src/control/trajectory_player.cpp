#include "aramis/control/trajectory_player.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

namespace aramis::control {

TrajectoryPlayer::TrajectoryPlayer(ControlUnit& unit, std::shared_ptr<const trajectory::JointTrajectory> trajectory,
                                   TrajectoryPlayerOptions options)
    : unit_(unit), trajectory_(std::move(trajectory)), options_(options) {
  if (!trajectory_ || trajectory_->cycles() == 0) throw std::invalid_argument("TrajectoryPlayer: empty trajectory");
  for (int track = 1; track <= trajectory::kExecutorTracks; ++track)
    if (trajectory_->drives(track)) tracks_.push_back(track);
  if (tracks_.empty()) throw std::invalid_argument("TrajectoryPlayer: the trajectory drives no track");
}

// Nothing may jump: every driven track must stand at the first set-point (docs/control.md).
void TrajectoryPlayer::start() {
  if (id_.load(std::memory_order_acquire) != 0) throw std::logic_error("TrajectoryPlayer::start twice");
  for (const int track : tracks_) {
    const RobotSample s = unit_.robot(track);  // throws for a track without a robot
    const model::Track& t = unit_.setup().track(track);
    if (!s.running || unit_.emergencyStopped())
      throw PlaybackRefused("track " + std::to_string(track) + " (" + t.name + ") is not running" +
                            (unit_.emergencyStopped() ? " (central stop: " + unit_.stopReason() + ")" : ""));
    const kinematics::Joints& first = trajectory_->joints(track).front().robot;
    for (int j = 0; j < kinematics::kRobotDof; ++j) {
      const double off_deg = kinematics::rad2deg(std::abs(s.measured[static_cast<std::size_t>(j)] - first[j]));
      if (!(off_deg <= options_.start_tolerance_deg)) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "track %d (%s): %s is %.2f deg from the trajectory's first set-point (tolerance %.2f deg); "
                      "move it there first",
                      track, t.name.c_str(), t.robot.joint_names[j].c_str(), off_deg, options_.start_tolerance_deg);
        throw PlaybackRefused(buf);
      }
    }
  }
  id_.store(unit_.play(trajectory_), std::memory_order_release);
}

double TrajectoryPlayer::progress() const {
  const std::uint64_t id = id_.load(std::memory_order_acquire);
  if (id == 0) return 0.0;
  double slowest = 1.0;
  for (const int track : tracks_) {
    const RobotSample s = unit_.robot(track);
    if (s.playback != id) return progress_.load();  // not taken up yet, or left (cancelled)
    if (s.playback_done || s.playback_length == 0) continue;
    slowest = std::min(slowest, static_cast<double>(s.playback_cycle) / static_cast<double>(s.playback_length));
  }
  double seen = progress_.load();
  while (slowest > seen && !progress_.compare_exchange_weak(seen, slowest)) {
  }
  return std::max(seen, slowest);
}

void TrajectoryPlayer::cancel() {
  cancelled_.store(true, std::memory_order_release);
  const std::uint64_t id = id_.load(std::memory_order_acquire);
  if (id != 0) unit_.cancelPlayback(id);
}

bool TrajectoryPlayer::unitStopped() const {
  if (unit_.emergencyStopped()) return true;
  return std::any_of(tracks_.begin(), tracks_.end(), [&](int track) { return !unit_.robot(track).running; });
}

bool TrajectoryPlayer::finished() const {
  const std::uint64_t id = id_.load(std::memory_order_acquire);
  if (id == 0) return false;
  if (cancelled_.load(std::memory_order_acquire) || unitStopped()) return true;
  return std::all_of(tracks_.begin(), tracks_.end(), [&](int track) {
    const RobotSample s = unit_.robot(track);
    return s.playback == id && s.playback_done;
  });
}

PlaybackResult TrajectoryPlayer::wait() {
  if (id_.load(std::memory_order_acquire) == 0) throw std::logic_error("TrajectoryPlayer::wait before start()");
  PlaybackResult r;
  std::vector<std::uint64_t> done_at(tracks_.size(), 0);
  while (!finished()) std::this_thread::sleep_for(options_.poll);
  r.cancelled = cancelled_.load(std::memory_order_acquire);
  r.completed = !r.cancelled && !unitStopped();
  // Settle: a few controller cycles after the last set-point, the controller reports where it went.
  if (r.completed) {
    for (std::size_t i = 0; i < tracks_.size(); ++i) done_at[i] = unit_.robot(tracks_[i]).controller_cycle;
    const auto until = std::chrono::steady_clock::now() + options_.settle_timeout;
    auto settled = [&] {
      for (std::size_t i = 0; i < tracks_.size(); ++i)
        if (unit_.robot(tracks_[i]).controller_cycle < done_at[i] + options_.settle_cycles) return false;
      return true;
    };
    while (!settled() && !unitStopped() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(options_.poll);
  }
  if (unit_.emergencyStopped()) {
    r.stop_reason = unit_.stopReason();
    r.completed = false;
  } else if (unitStopped()) {
    r.stop_reason = "the control unit stopped";
    r.completed = false;
  }
  for (const int track : tracks_) {
    const RobotSample s = unit_.robot(track);
    r.cycles = std::max(r.cycles, s.playback_cycle + 1);
    const kinematics::Joints& last = trajectory_->joints(track).back().robot;
    double worst = 0.0;
    for (int j = 0; j < kinematics::kRobotDof; ++j) {
      const auto i = static_cast<std::size_t>(j);
      worst = std::max(worst, std::abs(s.measured[i] - (r.completed ? last[j] : s.commanded[i])));
    }
    r.final_error.push_back({track, kinematics::rad2deg(worst)});
  }
  return r;
}

}  // namespace aramis::control
