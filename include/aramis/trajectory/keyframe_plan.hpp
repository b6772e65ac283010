#pragma once
// Key-frame plans of thesis 3.4.4 as data (docs/formats/keyframes.md): per track a timeline of
// key-frames {t, pose of the virtual instrument frame V in the basis frame 0, grip}, the interpolation policy
// and whether the motion stops at each key-frame. Loading is all or nothing: errors name the file and the key
// (ConfigError, "KF.json.keyframes[2].pose: ...").
#include <filesystem>
#include <string>
#include <vector>

#include "aramis/kinematics/frame.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/model/json_reader.hpp"

namespace aramis::trajectory {

// The longest plan or program, first key-frame to last (docs/formats/keyframes.md).
inline constexpr double kMaxPlanSpan = 3600.0;

enum class Interpolation { Linear, Spline };  // straight lines + slerp, or Hermite/TCB + quaternion spline
enum class Mode { Stop, NonStop };            // zero velocity at every key-frame, or only at the ends

const char* toString(Interpolation i);
const char* toString(Mode m);

// Kochanek-Bartels parameters of one key-frame (all 0: the tangent is the mean of the neighbouring chord
// velocities). continuity != 0 makes the velocity jump at the key-frame on purpose.
struct Tcb {
  double tension = 0.0, continuity = 0.0, bias = 0.0;
  bool zero() const { return tension == 0.0 && continuity == 0.0 && bias == 0.0; }
};

struct KeyFrame {
  double t = 0.0;         // s on the plan's timeline
  kinematics::Pose pose;  // frame V, basis frame 0, mm and unit quaternion
  double grip = 0.0;      // 0 open, 1 closed; a step at t (docs/formats/trajectory.md)
  Tcb tcb;
};

struct KeyFramePlan {
  int track = 1;  // docs/formats/trajectory.md: 1 right, 2 left, 3 assistant, 4 camera
  Interpolation interpolation = Interpolation::Spline;
  Mode mode = Mode::NonStop;
  std::vector<KeyFrame> keyframes;  // strictly increasing t

  std::size_t segments() const { return keyframes.empty() ? 0 : keyframes.size() - 1; }
  double startTime() const { return keyframes.front().t; }
  double endTime() const { return keyframes.back().t; }
  // Throws ConfigError (prefixed with `context`) unless the plan can be interpolated: a track 1..4, at least
  // two key-frames, finite strictly increasing times, unit quaternions, grip in [0, 1], |tension|,
  // |continuity|, |bias| <= 1.
  void validate(const std::string& context = "plan") const;
  // Later key-frames (index > segment) move by `extra_s`: segment i..i+1 lasts extra_s longer.
  void stretchSegment(std::size_t segment, double extra_s);
};

// Several tracks planned together (the "plans" extension of docs/formats/keyframes.md); one track per plan.
struct KeyFrameProgram {
  std::vector<KeyFramePlan> plans;
  double startTime() const;
  double endTime() const;
  const KeyFramePlan* plan(int track) const;  // nullptr when the track has no plan
};

// One plan object of format 5; errors name the reader's context and the key.
KeyFramePlan parsePlan(const model::JsonReader& node);

// Format 5 files: a single plan object, or {"plans": [plan, ...]} with distinct tracks.
KeyFrameProgram loadKeyFrames(const std::filesystem::path& file);
KeyFrameProgram parseKeyFrames(const std::string& json_text, const std::string& context);
// The text of a program: a single plan as the plain format-5 object, several as {"plans": [...]}.
std::string keyFramesJson(const KeyFrameProgram& program);
std::string keyFramesJson(const KeyFramePlan& plan);
// Written atomically (FILE.tmp, then rename). Throws std::runtime_error on an I/O failure.
void saveKeyFrames(const std::filesystem::path& file, const KeyFrameProgram& program);

// Inserts a stored part of a trajectory into a plan (thesis 3.4.4): the key-frames of `part` with
// from_s <= t <= to_s, shifted so that the first lands at `at_s`. Key-frames of `into` at or after at_s move
// later by the part's length (to_s - from_s) plus `gap_s`, the time from the part's last key-frame to the
// next one of `into`. Throws ConfigError when the result is not a valid plan (e.g. at_s not after the
// previous key-frame, or an empty part).
KeyFramePlan insertPart(const KeyFramePlan& into, const KeyFramePlan& part, double from_s, double to_s, double at_s,
                        double gap_s);

}  // namespace aramis::trajectory
