#pragma once
// Synthetic knot-tying demonstrations (docs/skill.md "The shipped knot task") in format 1 with ground truth:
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

// Speed profile of the continuous 1.2+1.3 motion (and of 1.4) when a speed is given: one minimum-jerk motion whose
// mean speed is the given speed, or a constant cruise at that speed with 0.3 s smooth ramps.
enum class SpeedStyle { kMinJerk, kConstant };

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
  bool missing_grasp = false;      // the left gripper never closes on the thread (2.3)
  bool non_planar = false;         // the winding 1.3 leaves its plane
  bool truncated = false;          // the recording stops during the tightening 1.5/2.4
  bool hesitation = false;         // a stop inside the winding 1.3 (a too early movement cluster)
  bool toggle = false;             // an unintended close/open of the left gripper on the way to the thread (2.3)
  bool truncate_in_grasp = false;  // with truncated: the recording stops during 2.3 (before the close) instead

  // The widened space (docs/skill.md "Synthesizer"). Every default keeps the demonstrations above
  // unchanged (same random draws), so the tests that rely on them see the same recordings.
  double speed_mm_s = 0.0;                  // tip speed of 1.1, 1.2+1.3, 1.4, 2.1, 2.3 (8..30; 0: the fixed durations)
  SpeedStyle style = SpeedStyle::kMinJerk;  // how 1.2+1.3 (and 1.4) run at that speed
  double radius_mm = 0.0;                   // winding radius (0: random 10..14 mm)
  double side_tilt_deg = 0.0;               // sidestep plane against the winding plane (0: random 35..45 deg)
  double sync_scale = 0.3;                  // 2.2 copies 1.3 scaled by this (0.3..0.7)
  double sync_rotation_deg = 0.0;           // ... rotated in the winding plane by this (about +-15 deg)
  bool sync_flip = false;                   // ... reflected about the plane's y axis instead of point-mirrored
  double left_drift_mm = 0.0;               // the left tip drifts this far in the winding plane during 1.3
  double dwell_s = 0.0;                     // rest between tasklets (0.3..0.6 s; 0: the fixed gaps)
  double time_jitter = 0.0;   // per-track sample times jittered by +- this fraction of the period (0: every row of
                              // a sample instant shares exactly the same t)
  double hesitation_s = 0.0;  // the hesitation's stop (0: random 0.45..0.75 s)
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
  // Figures of the noiseless motion (reports, tests): loops of 1.3 around the winding position and around the
  // moving left tip (winding plane), the tip speed when 1.2 passes the contact, the median speed over 1.2+1.3.
  double loops = 0.0, relative_loops = 0.0, contact_speed_mm_s = 0.0, winding_speed_mm_s = 0.0;
  nlohmann::json truthJson() const;  // windows, validity, expected reason and the figures
};

SynthDemo synthesizeKnotDemo(const SynthOptions& options);

// Options from JSON / command-line style keys (tools/synth-demo): seed, rate, rotation
// [qw,qx,qy,qz] or rpy_deg [r,p,y], translation, speed_variation, tremor, idle_start,
// idle_end, loops, pre_grasp, thread_end, speed, style ("min-jerk" | "constant"), radius,
// side_tilt_deg, sync_scale, sync_rotation_deg, sync_flip, left_drift, dwell, time_jitter,
// hesitation_s, and fault names (truncated_grasp: truncated during 2.3). Values outside
// their ranges throw std::invalid_argument (so does synthesizeKnotDemo).
SynthOptions synthOptionsFromJson(const nlohmann::json& j);

}  // namespace aramis::skill
