#pragma once
// Execution of a checked key-frame program (thesis 3.4.4): the joint-space trajectory the controllers follow,
// one set-point per track and robot cycle, behind the small interface the ControlUnit consumes.
//
// A JointTrajectory can only be made from a PlanCheck that passed (PlanRefused otherwise), so a plan that
// collides, is unreachable or too fast cannot be executed until it is replanned. It is immutable after
// construction: the ControlUnit's real-time loop may read it from any thread without synchronisation, and
// setpoint() does not allocate.
#include <array>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "aramis/kinematics/arm_kinematics.hpp"
#include "aramis/trajectory/plan_check.hpp"

namespace aramis::trajectory {

class PlanRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExecutorTracks = 4;

// The set-points of one robot cycle: per track id - 1, whether the program drives it and where to.
struct Setpoints {
  double t = 0.0;  // plan time of the cycle
  std::array<bool, kExecutorTracks> active{};
  std::array<kinematics::ArmJoints, kExecutorTracks> joints{};  // controller joints q and instrument joints
  std::array<double, kExecutorTracks> grip{};
};

class TrajectoryExecutor {
 public:
  virtual ~TrajectoryExecutor() = default;
  virtual double cycleSeconds() const = 0;
  virtual std::size_t cycles() const = 0;  // set-points from the first to the last key-frame, both included
  // The set-points of cycle k (0 .. cycles() - 1); false past the end (out untouched).
  virtual bool setpoint(std::size_t cycle, Setpoints& out) const = 0;
};

// The joint trajectory of a checked program, sampled at the check's cycle.
class JointTrajectory final : public TrajectoryExecutor {
 public:
  // Throws PlanRefused with the check's problems when it did not pass.
  explicit JointTrajectory(const PlanCheck& check);

  double cycleSeconds() const override { return cycle_s_; }
  std::size_t cycles() const override { return times_.size(); }
  bool setpoint(std::size_t cycle, Setpoints& out) const override;

  const std::vector<double>& times() const { return times_; }
  // The joints of one track (id 1..4) at every cycle; empty when the program does not drive it.
  const std::vector<kinematics::ArmJoints>& joints(int track) const;
  bool drives(int track) const { return !joints(track).empty(); }
  // First set-point to last, s.
  double duration() const { return times_.empty() ? 0.0 : times_.back() - times_.front(); }
  // The set-point of a driven track at t s after the first one, linear between the sampled set-points (robot and
  // instrument joints), the first before 0, the last from duration() on. O(1), no allocation: the ControlUnit's
  // robot threads sample it at their controller's cycles (docs/control.md "Set-points on the controller's clock").
  kinematics::ArmJoints at(int track, double t) const;

 private:
  double cycle_s_ = 0.0;
  std::vector<double> times_;
  std::array<std::vector<kinematics::ArmJoints>, kExecutorTracks> joints_;
  std::array<std::vector<double>, kExecutorTracks> grip_;
};

}  // namespace aramis::trajectory
