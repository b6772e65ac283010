#pragma once
// TrajectoryPlayer: executes a trajectory::JointTrajectory on a running ControlUnit with set-points on the controller's
// clock (ControlUnit::play, docs/control.md "Set-points on the controller's clock"): each robot thread samples the
// trajectory at the controller time of the cycle its command is used in, so a constant-speed motion moves the same
// step in every controller cycle. The unit's joint and speed limits and its collision gate apply as to any command.
//
// Nothing may jump: start() refuses (PlaybackRefused naming the track, the joint and the degrees) when a driven
// track's measured posture is farther than `start_tolerance_deg` from the trajectory's first set-point, before
// anything moves. Then progress() (0..1, any thread: a GUI progress bar), cancel() (every track holds where it
// is), finished() and wait() (the result: cycles, final error per track, the stop reason if the unit stopped).
//
// Usage (keyframes --execute, skill execution), on a started unit whose tracks stand at the first set-point:
//   auto trajectory = std::make_shared<const trajectory::JointTrajectory>(check);  // a checked plan (else PlanRefused)
//   control::TrajectoryPlayer player(unit, trajectory);
//   player.start();                                       // throws PlaybackRefused: nothing moved
//   while (!player.finished()) showProgress(player.progress());  // any thread; cancel() from any thread too
//   const control::PlaybackResult r = player.wait();      // r.stop_reason non-empty: e-stop, link fault, gate
// (The player checks the posture at start(); the unit itself takes any trajectory up, within its speed limits.)
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "aramis/control/control_unit.hpp"
#include "aramis/trajectory/trajectory_executor.hpp"

namespace aramis::control {

// The start refused: a driven track is not at the trajectory's first set-point (or the unit is not running).
class PlaybackRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TrackPlaybackError {
  int track = 0;
  // The largest |measured - set-point| over the robot joints: the trajectory's last set-point after it completed
  // and settled, else the last command sent (where the track holds).
  double error_deg = 0.0;
};

struct PlaybackResult {
  std::uint64_t cycles = 0;  // controller cycles played: the highest set-point index sent on any track, plus 1
  bool completed = false;    // every track got the last set-point
  bool cancelled = false;
  std::string stop_reason;  // the unit's stop reason when it stopped during the playback (e-stop, link, gate)
  std::vector<TrackPlaybackError> final_error;  // per driven track, ascending id
};

struct TrajectoryPlayerOptions {
  double start_tolerance_deg = 0.5;
  // After the last set-point was sent: controller cycles to wait before the final error is measured (the
  // controller reports a command's encoders one cycle later, docs/protocols/melfa.md), and at most this long.
  std::uint64_t settle_cycles = 3;
  std::chrono::milliseconds settle_timeout{2000};
  std::chrono::milliseconds poll{2};  // wait()'s polling period
};

class TrajectoryPlayer {
 public:
  TrajectoryPlayer(ControlUnit& unit, std::shared_ptr<const trajectory::JointTrajectory> trajectory,
                   TrajectoryPlayerOptions options = {});
  ~TrajectoryPlayer() = default;
  TrajectoryPlayer(const TrajectoryPlayer&) = delete;
  TrajectoryPlayer& operator=(const TrajectoryPlayer&) = delete;

  // Checks the start postures, then hands the trajectory to the unit. Once; throws PlaybackRefused.
  void start();
  // Any thread. The fraction of the trajectory's set-points sent (the slowest track), 0 before start().
  double progress() const;
  // Any thread: the driven tracks hold the last command sent. Idempotent.
  void cancel();
  // Any thread: every track got the last set-point, or cancelled, or the unit stopped.
  bool finished() const;
  // Blocks until finished(), then (after the last set-point) lets the controllers settle and measures the error.
  PlaybackResult wait();
  const std::vector<int>& tracks() const { return tracks_; }

 private:
  bool unitStopped() const;

  ControlUnit& unit_;
  std::shared_ptr<const trajectory::JointTrajectory> trajectory_;
  TrajectoryPlayerOptions options_;
  std::vector<int> tracks_;  // driven tracks, ascending
  std::atomic<std::uint64_t> id_{0};
  std::atomic<bool> cancelled_{false};
  mutable std::atomic<double> progress_{0.0};  // high-water mark: a cancelled playback keeps its progress
};

}  // namespace aramis::control
