#pragma once
// Collision model of a set-up (thesis 3.2, docs/collision.md): oriented boxes around every moving part of
// the four arms (robot links from the robot description, instrument shaft and wrist from the instrument
// description) and around the scene objects, a per-arm AABB as broad phase and the exact OBB test of
// obb.hpp for the pairs the rules select.
//
// Pair rules (CollisionRules):
//  * arm against arm: every part of one arm (robot links, instrument shaft and wrist) against every part of
//    the other, when the two arms' AABBs overlap;
//  * within one arm (self collision): parts on non-adjacent frames only. The frames carrying boxes are ordered
//    base, link 1 .. link 6 (flange), instrument base I (on the flange), wrist joint L; two parts are adjacent
//    when they hang on the same frame or on consecutive frames of that list (a link without boxes is skipped,
//    so the enlarged wrist box of link 5 is adjacent to the shaft when the flange has no box of its own);
//  * robot links against every scene object, the patient body included;
//  * instrument parts against every scene object except the patient body (CollisionRules::body_names): shaft
//    and wrist are inside the patient by design, entering through the port.
//  Scene objects are fixed and never tested against each other.
//
// A model is a reusable workspace: check() writes the world boxes of the last query (worldBoxes(), for views)
// and is not thread-safe; give every thread its own copy.
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "aramis/collision/obb.hpp"
#include "aramis/kinematics/arm_kinematics.hpp"
#include "aramis/model/setup.hpp"

namespace aramis::collision {

inline constexpr int kMaxTracks = 4;
// Joints of every track, indexed by track id - 1 (track 1, right, is element 0). Ids a set-up lacks are ignored.
using TrackJoints = std::array<kinematics::ArmJoints, kMaxTracks>;

// Frames a part can hang on: robot links 0 (base) .. 6 (flange), then the instrument frames of
// TrocarKinematics::instrumentFrames: I (instrument base on the flange, z along the shaft) and L (wrist
// joint at the shaft end, x along the wrist link).
inline constexpr int kInstrumentBaseFrame = kinematics::kRobotDof + 1;
inline constexpr int kWristFrame = kinematics::kRobotDof + 2;
inline constexpr int kArmFrames = kinematics::kRobotDof + 3;

// A box rigid in one frame of an arm.
struct PartShape {
  std::string name;  // "upper-arm", "shaft", "wrist"
  int frame = 0;     // 0 .. 6 robot links, kInstrumentBaseFrame, kWristFrame
  Transform frame_T_box = Transform::Identity();
  Vector3 half_mm = Vector3::Zero();
  bool instrument() const { return frame >= kInstrumentBaseFrame; }
};

// The boxes of one arm: the robot's LinkBoxes, then the instrument's shaft (frame I: a square prism of the
// shaft diameter from the flange, z = 0, to the wrist joint, z = shaft length) and, for a wristed
// instrument, the wrist (frame L: from one shaft radius behind L to one radius beyond the tip V, shaft
// diameter wide: it covers the wrist joint and the closed jaws).
std::vector<PartShape> armParts(const model::RobotDescription& robot, const model::InstrumentDescription& instrument);

struct PartRef {
  int track = 0;  // 1..4 for a part of that track's arm; 0 for a scene object
  int index = 0;  // into the arm's parts (armParts order) or the scene objects (SetUp::scene order, then added)
  bool scene() const { return track == 0; }
  friend bool operator==(const PartRef&, const PartRef&) = default;
};

struct PartPair {
  PartRef a, b;  // a's arm before b's (lower track id first); scene objects come last
};

struct CollisionReport {
  std::vector<PartPair> pairs;  // every colliding pair
  int tested_pairs = 0;         // narrow-phase OBB tests run after the AABB broad phase
  // With check(..., separation = true): the smallest Euclidean distance over all pairs the rules select
  // (0 when something collides) and the pair that has it; +inf when no pair is selected.
  double min_separation_mm = std::numeric_limits<double>::infinity();
  PartPair closest;
  bool collision() const { return !pairs.empty(); }
};

struct CollisionRules {
  bool self_collision = true;            // non-adjacent parts of one arm
  bool instrument_vs_instrument = true;  // shaft and wrist of one track against those of another
  // Two instruments' parts of which one is a wrist are not tested: a skill whose instruments touch at the jaws
  // (knot tying, skill::InstantiationSettings::instrument_contacts, docs/skill.md) is executed with the contacts its
  // instantiation allowed.
  bool instrument_wrist_contacts = false;
  // Scene objects the instruments enter through their ports: tested against robot links only.
  std::vector<std::string> body_names = {"patient"};
  double tolerance_mm = kTouchToleranceMm;  // closed-box slack of intersects()
};

// One box in the basis frame, for views: which part, where, and whether it collided in the last check().
struct WorldBox {
  PartRef part;
  Obb box;
  bool colliding = false;
};

class SetUpCollisionModel {
 public:
  explicit SetUpCollisionModel(const model::SetUp& setup, CollisionRules rules = {});

  // An obstacle inserted into the scene (basis frame); `body` marks it as entered by the instruments like
  // the patient. Rebuilds the pair lists: not for the hot path. Returns its PartRef.
  PartRef addSceneObject(const std::string& name, const Obb& box, bool body = false);

  // World boxes of every part for these joints (no tests).
  void update(const TrackJoints& joints);
  // update() and every colliding pair into `report` (its storage is reused: after the first call no
  // allocation). separation = true also finds the minimum separation (exact distances, pruned by the AABB
  // distance and the SAT gap; only computed when nothing collides).
  void check(const TrackJoints& joints, CollisionReport& report, bool separation = false);
  CollisionReport check(const TrackJoints& joints, bool separation = false);
  // update() and stop at the first colliding pair: the gate of teleoperation and of the planners.
  bool collides(const TrackJoints& joints);

  // Hooks for views: the boxes of the last update()/check(), flagged where they collided in the last check().
  const std::vector<WorldBox>& worldBoxes() const { return boxes_; }
  const WorldBox& worldBox(PartRef part) const;
  std::string partName(PartRef part) const;  // "right.upper-arm", "scene.table"
  bool instrumentPart(PartRef part) const;   // shaft or wrist of an instrument
  // Whether the rules test this pair (for references and tools; false for a part against itself).
  bool tested(PartRef a, PartRef b) const;
  std::size_t pairCount() const { return pairs_.size(); }  // pairs the rules select
  // Each track's home posture (robot home, instrument joints 0).
  TrackJoints homeJoints() const;
  const CollisionRules& rules() const { return rules_; }

 private:
  // One standard DH link with its angle-independent terms (theta = sign * q + offset).
  struct DhLink {
    double cos_alpha, sin_alpha, a_mm, d_mm, sign, offset_rad;
  };
  struct Frame {  // basis_T_frame without the Isometry wrapper
    Matrix3 r;
    Vector3 p;
  };
  struct Arm {
    int track_id;
    std::string name;
    Transform basis_T_base;  // basis_T_robot * the chain's fixed base transform
    std::array<DhLink, kinematics::kRobotDof> links;
    Matrix3 flange_R_instrument;  // the excentricity tilt E of trocar.hpp (F_R_I)
    bool tilted;                  // E is not the identity
    double shaft_length_mm;
    kinematics::Joints home;
    std::array<int, kArmFrames> frame_rank;  // position among the frames carrying boxes (adjacency rule)
    std::vector<PartShape> parts;
    std::vector<std::uint8_t> part_rotated;  // frame_T_box has a rotation (else the box axes are the frame's)
    int first_box;                           // index of its first part in boxes_
  };
  struct SceneObject {
    std::string name;
    bool body;
  };
  // Pairs of box indices grouped by the two bodies (arms or scene objects) they belong to, so that one
  // AABB test of the bodies skips the whole group.
  struct PairGroup {
    int body_a, body_b;
    int begin, end;
  };

  static void armFrames(const Arm& arm, const kinematics::ArmJoints& joints, std::array<Frame, kArmFrames>& frames);
  void rebuildPairs();
  int boxIndex(PartRef part) const;
  bool pairSelected(int box_a, int box_b) const;
  template <class OnHit>
  int narrowPhase(OnHit&& on_hit);
  void findMinSeparation(CollisionReport& report) const;
  PartPair pairOf(int box_a, int box_b) const { return {boxes_[box_a].part, boxes_[box_b].part}; }

  CollisionRules rules_;
  std::vector<Arm> arms_;
  std::vector<SceneObject> scene_;
  std::vector<WorldBox> boxes_;
  std::vector<int> box_body_;    // body of each box: arm index, or arms_.size() + scene index
  std::vector<int> body_begin_;  // boxes of body k: [body_begin_[k], body_begin_[k + 1])
  std::vector<Aabb> box_aabbs_;
  std::vector<Aabb> body_aabbs_;    // arms, then scene objects
  std::vector<std::uint8_t> near_;  // scratch of narrowPhase: box overlaps the other body of the group
  std::vector<PairGroup> groups_;
  std::vector<std::array<std::uint16_t, 2>> pairs_;
};

}  // namespace aramis::collision
