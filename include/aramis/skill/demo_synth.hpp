#pragma once
// Synthetic knot-tying demonstrations (spec/knot-task.md) in format 1 with ground truth:
// the true end-time window of every learned tasklet. Used by tools/synth-demo and the
// acceptance tests (docs/skill.md). Geometry is built in the task frame and mapped into
// the basis by a rigid pose; human-like speed variation, 8-12 Hz tremor, idle chunks at
// both ends and optional faults are added.
#include <Eigen/Geometry>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aramis/io/trajectory_csv.hpp"
#include "aramis/skill/task.hpp"

namespace aramis::skill {

struct SynthOptions {
  std::uint64_t seed = 1;
  double rate_hz = 200.0;                                        // 100 Hz .. 1 kHz (any positive rate works)
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // basis_R_task
  Eigen::Vector3d translation{0.0, 120.0, 0.0};                  // basis position of the task origin, mm
  double time_offset_s = 0.0;                                    // origin of the CSV time base
  double speed_variation = 0.15;                                 // each segment's duration scaled by 1 +- this
  double tremor_mm = 0.3;                                        // amplitude of the 8-12 Hz tremor
  double idle_start_s = 1.0, idle_end_s = 1.0;
  bool pre_grasp = false;                         // the recording starts before the initial condition holds
  double loops = 0.0;                             // winding loops of 1.3 (0: random in 1.2..1.6)
  Eigen::Vector3d thread_end{40.0, -12.0, 18.0};  // loose thread end held by the assistant (task frame, mm; +-3 jitter)
  // Faults.
  bool missing_grasp = false;  // the left gripper never closes on the thread (2.3)
  bool non_planar = false;     // the winding 1.3 leaves its plane
  bool truncated = false;      // the recording stops during the tightening 1.5/2.4
  bool hesitation = false;     // a stop inside the winding 1.3 (a too early movement cluster)
  bool toggle = false;         // an unintended close/open of the left gripper on the way to the thread (2.3)
};

struct TruthWindow {
  TaskletRef id;
  double lo = 0.0, hi = 0.0;  // the tasklet's end must lie in [lo, hi] (CSV time base)
};

struct SynthDemo {
  io::Recording recording;
  std::vector<TruthWindow> truth;
  bool valid = true;                       // an instance of the task
  std::vector<std::string> expect_reason;  // invalid: the reason must name one of these tasklets
  nlohmann::json truthJson() const;
};

SynthDemo synthesizeKnotDemo(const SynthOptions& options);

// Options from JSON / command-line style keys (tools/synth-demo): seed, rate, rotation
// [qw,qx,qy,qz] or rpy_deg [r,p,y], translation, speed_variation, tremor, idle_start,
// idle_end, loops, pre_grasp, and fault names.
SynthOptions synthOptionsFromJson(const nlohmann::json& j);

}  // namespace aramis::skill
