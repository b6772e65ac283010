#pragma once
// The stylus of a simulated master driven by a person (docs/hal.md "HandStylus"): the GUI's master pad or a 3D
// mouse writes it, the ControlUnit's PHANToM thread reads it every servo frame through handScript() as the
// StylusScript of a SimulatedPhantom.
//
// Pose convention: that of StylusSample (simulated_phantom.hpp): the position is the offset from the device's
// workspace centre in frame P (mm), the orientation is the stylus orientation in P. The identity orientation at
// the centre is the rest pose.
//
// Workspace: positions are kept inside an axis-aligned box of frame P around the centre, half extents
// defaultHandStylusBox() = (40, 60, 40) mm unless given. For the shipped Premium 1.5 around its default centre
// (defaultWorkspaceCenter: about (-306, 0, -58) mm) every point of that box is reachable within the joint limits
// and outside the singular region near the axis of servo 1 (tests/hal/hand_stylus_test.cpp checks a grid of it),
// so a simulated master built on a HandStylus never leaves its workspace. A move beyond a face stops at the face
// (per axis: the stylus slides along it). Non-finite inputs are ignored.
//
// Threads: any thread may write (writers are serialised by a mutex held for a few arithmetic operations); the
// reader (the servo thread) never takes that mutex: every change is published through a single-writer
// concurrency::Seqlock, so a read is a handful of atomic loads, correct under the C++ memory model.
#include <cstdint>
#include <memory>
#include <mutex>

#include "aramis/concurrency/seqlock.hpp"
#include "aramis/hal/simulated_phantom.hpp"

namespace aramis::hal {

// (40, 60, 40) mm: half extents in x_P, y_P, z_P of the box the hand stylus stays in (80 x 120 x 80 mm).
kinematics::Vector3 defaultHandStylusBox();

class HandStylus {
 public:
  // `half_extent_mm`: the box around the centre; each component > 0 (else std::invalid_argument).
  explicit HandStylus(const kinematics::Vector3& half_extent_mm = defaultHandStylusBox());
  HandStylus(const HandStylus&) = delete;
  HandStylus& operator=(const HandStylus&) = delete;

  // ---- writers (any thread) ----
  // The whole sample: position clamped into the box, orientation re-orthonormalised.
  void set(const StylusSample& sample);
  // Pose only (the button stays).
  void setPose(const kinematics::Transform& pose);
  // Moves the position by `delta_mm` (frame P), clamped into the box per axis.
  void moveBy(const kinematics::Vector3& delta_mm);
  // Turns the stylus about its own point by the rotation vector `axis_angle_rad` (axis in frame P times the angle):
  // R <- Rot(axis, angle) R. The position does not change.
  void rotateBy(const kinematics::Vector3& axis_angle_rad);
  void setButton(bool down);
  // Back to the rest pose: the centre of the workspace and the identity orientation; the button stays.
  void centre();

  // ---- reader (any thread, never blocks on a writer) ----
  // The latest complete sample (retries while a store overlaps, which takes nanoseconds).
  StylusSample sample() const;
  // At most `attempts` tries; false (and `out` untouched) if a store overlapped each: for a real-time thread.
  bool trySample(StylusSample& out, int attempts = 4) const;
  // Grows by one with every change published: a view redraws when it moves.
  std::uint64_t version() const;

  const kinematics::Vector3& halfExtent() const { return half_extent_; }
  // `offset_mm` clamped into the box.
  kinematics::Vector3 clamp(const kinematics::Vector3& offset_mm) const;

 private:
  // What the seqlock carries: trivially copyable.
  struct Published {
    double position_mm[3];
    double quaternion[4];  // w, x, y, z
    bool button;
  };
  struct Current {
    kinematics::Vector3 position_mm = kinematics::Vector3::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    bool button = false;
  };
  void publish();  // with mutex_ held
  static StylusSample toSample(const Published& p);

  kinematics::Vector3 half_extent_;
  std::mutex mutex_;  // serialises the writers; guards current_ and the store side of published_
  Current current_;
  concurrency::Seqlock<Published> published_;
};

// The StylusScript of a SimulatedPhantom that follows `hand`: every servo frame the latest sample (a bounded read;
// while a store overlaps every attempt, the previous frame's sample holds). The script shares ownership of `hand`.
StylusScript handScript(std::shared_ptr<const HandStylus> hand);

}  // namespace aramis::hal
