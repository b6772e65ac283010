#pragma once
// The teleoperation gate with the user's scene objects (docs/control.md "Scene objects in the gate"): the GUI
// thread publishes the objects of its scene browser (collision::SceneObject) on a SceneObstacleBoard; the
// collision gate of every robot thread (SceneCollisionGate, one per thread as ControlUnit::setGate makes them)
// sees a new publication at the start of its next check and from then on tests the commanded joints against
// the set-up's fixed scene and these objects. The board lives as long as whoever holds it (a shared_ptr): the
// GUI's model keeps one across the control units it starts and stops (servos off and on).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "aramis/collision/scene_objects.hpp"
#include "aramis/concurrency/seqlock.hpp"
#include "aramis/control/control_unit.hpp"

namespace aramis::control {

namespace scene_gate_detail {
inline constexpr std::size_t kCapacity = 64;
inline constexpr std::size_t kNameLength = 31;
// One object as the seqlock carries it (trivially copyable).
struct Box {
  std::array<double, 15> geometry{};  // centre, axes (column-major), half extents
  std::array<char, kNameLength + 1> name{};
};
struct Snapshot {
  std::uint32_t count = 0;
  std::array<Box, kCapacity> boxes{};
};
}  // namespace scene_gate_detail

// Immutable snapshots of the objects through the single-writer seqlock of concurrency/seqlock.hpp: no lock, no
// data race under the C++ memory model. One thread publishes; any number of threads read.
class SceneObstacleBoard {
 public:
  static constexpr std::size_t kCapacity = scene_gate_detail::kCapacity;      // objects per snapshot
  static constexpr std::size_t kNameLength = scene_gate_detail::kNameLength;  // characters of a name kept

  // Writer side (one thread). Beyond kCapacity objects the last slot holds one axis-aligned box around all the
  // objects from the kCapacity-th on (named "merged"): coarser, never missing one.
  void publish(const std::vector<collision::SceneObject>& objects);
  // Completed publications (the empty initial snapshot counts as one): cheap, for a reader to see a new one.
  std::uint64_t version() const { return snapshot_.version(); }
  // Reader side: the latest complete snapshot into `out` (allocates) and the version() read before it; false
  // (nothing touched) when publications overlapped each of the bounded attempts (a real-time reader tries again
  // next cycle).
  bool tryRead(std::vector<collision::SceneObject>& out, std::uint64_t& version) const;

  // What publish() stores for these objects.
  static std::vector<collision::SceneObject> fitted(const std::vector<collision::SceneObject>& objects);

 private:
  using Snapshot = scene_gate_detail::Snapshot;
  concurrency::Seqlock<Snapshot> snapshot_;
};

// CollisionGate of the set-up with the board's objects added to its scene. Each check first compares the board's
// version with the one in use (one acquire load); after a publication it copies the snapshot and rebuilds its
// collision model, which allocates in the robot thread on that one cycle (an edit of the scene by the user, never
// the steady state). A snapshot that could not be read is read again the next cycle; until then the previous
// objects gate.
class SceneCollisionGate final : public CycleGate {
 public:
  SceneCollisionGate(std::shared_ptr<const model::SetUp> setup, std::shared_ptr<const SceneObstacleBoard> board,
                     collision::CollisionRules rules = {});
  std::string check(const collision::TrackJoints& commanded) override;
  void allowInstrumentContacts(bool allowed) override { gate_->allowInstrumentContacts(contacts_ = allowed); }
  // The objects of the snapshot in use and its version.
  std::size_t objectCount() const { return objects_.size(); }
  std::uint64_t version() const { return seen_; }

 private:
  void refresh();

  std::shared_ptr<const model::SetUp> setup_;
  std::shared_ptr<const SceneObstacleBoard> board_;
  collision::CollisionRules rules_;
  std::vector<collision::SceneObject> objects_;
  std::uint64_t seen_ = 0;
  std::unique_ptr<CollisionGate> gate_;
  bool contacts_ = false;
};

// For ControlUnit::setGate: one SceneCollisionGate per robot thread, all reading `board`.
GateFactory sceneCollisionGates(const model::SetUp& setup, std::shared_ptr<const SceneObstacleBoard> board,
                                collision::CollisionRules rules = {});

}  // namespace aramis::control
