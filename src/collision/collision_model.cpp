#include "aramis/collision/collision_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace aramis::collision {

namespace {

bool isBody(const std::string& name, const std::vector<std::string>& body_names) {
  return std::find(body_names.begin(), body_names.end(), name) != body_names.end();
}

// Rank of each frame among those that carry boxes, in kinematic order base .. flange, I, L (-1: no box).
std::array<int, kArmFrames> frameRanks(const std::vector<PartShape>& parts) {
  std::array<bool, kArmFrames> used{};
  for (const PartShape& p : parts) used[static_cast<std::size_t>(p.frame)] = true;
  std::array<int, kArmFrames> rank{};
  int next = 0;
  for (std::size_t f = 0; f < used.size(); ++f) rank[f] = used[f] ? next++ : -1;
  return rank;
}

}  // namespace

std::vector<PartShape> armParts(const model::RobotDescription& robot, const model::InstrumentDescription& instrument) {
  std::vector<PartShape> parts;
  for (const model::LinkBox& b : robot.collision_boxes) parts.push_back({b.name, b.link, b.link_T_box, b.half_mm});
  const double r = 0.5 * instrument.shaft_diameter_mm;
  const double l = instrument.geometry.shaft_length_mm;
  // Shaft: along z of the instrument base frame I, from the flange (z = 0) to the wrist joint L (z = l).
  parts.push_back(
      {"shaft", kInstrumentBaseFrame, kinematics::translation(Vector3(0.0, 0.0, 0.5 * l)), Vector3(r, r, 0.5 * l)});
  if (instrument.has_wrist) {
    // Wrist: along x of frame L, from one radius behind L to one radius beyond the tip V (x = w).
    const double w = instrument.geometry.wrist_length_mm;
    parts.push_back(
        {"wrist", kWristFrame, kinematics::translation(Vector3(0.5 * w, 0.0, 0.0)), Vector3(0.5 * w + r, r, r)});
  }
  return parts;
}

SetUpCollisionModel::SetUpCollisionModel(const model::SetUp& setup, CollisionRules rules) : rules_(std::move(rules)) {
  int first = 0;
  for (const model::Track& t : setup.tracks) {
    std::vector<PartShape> parts = armParts(t.robot, t.instrument);
    const auto ranks = frameRanks(parts);
    const int count = static_cast<int>(parts.size());
    std::array<DhLink, kinematics::kRobotDof> links{};
    for (std::size_t i = 0; i < links.size(); ++i) {
      const kinematics::DhRow& row = t.robot.chain.standardRows()[i];
      links[i] = {std::cos(row.alpha_rad), std::sin(row.alpha_rad), row.a_mm, row.d_mm, row.sign, row.offset_rad};
    }
    std::vector<std::uint8_t> rotated(parts.size());
    for (std::size_t i = 0; i < parts.size(); ++i) rotated[i] = !parts[i].frame_T_box.linear().isIdentity(0.0);
    const double l = t.instrument.geometry.shaft_length_mm;
    const Matrix3 tilt = t.excentricity.tilt(l);
    arms_.push_back(Arm{t.id, t.name, t.mounting.basisTRobot() * t.robot.chain.base(), links, tilt,
                        !tilt.isIdentity(0.0), l, t.home, ranks, std::move(parts), std::move(rotated), first});
    for (int i = 0; i < count; ++i) boxes_.push_back({PartRef{t.id, i}, Obb{}, false});
    first += count;
  }
  for (std::size_t k = 0; k < setup.scene.size(); ++k) {
    const model::SceneBox& s = setup.scene[k];
    scene_.push_back({s.name, isBody(s.name, rules_.body_names)});
    boxes_.push_back({PartRef{0, static_cast<int>(k)}, Obb::fromPose(s.basis_T_box, s.half_extent_mm), false});
  }
  rebuildPairs();
  update(homeJoints());
}

PartRef SetUpCollisionModel::addSceneObject(const std::string& name, const Obb& box, bool body) {
  const PartRef ref{0, static_cast<int>(scene_.size())};
  scene_.push_back({name, body || isBody(name, rules_.body_names)});
  boxes_.push_back({ref, box, false});
  rebuildPairs();
  return ref;
}

// Bodies, box AABBs of the fixed scene and the selected pairs grouped by body pair.
void SetUpCollisionModel::rebuildPairs() {
  const int boxes = static_cast<int>(boxes_.size());
  if (boxes > 65535) throw std::length_error("collision model: too many boxes");
  const int arms = static_cast<int>(arms_.size());
  box_body_.assign(boxes_.size(), 0);
  for (int a = 0; a < arms; ++a)
    for (std::size_t i = 0; i < arms_[a].parts.size(); ++i) box_body_[arms_[a].first_box + i] = a;
  const int first_scene = arms_.empty() ? 0 : arms_.back().first_box + static_cast<int>(arms_.back().parts.size());
  for (int b = first_scene; b < boxes; ++b) box_body_[b] = arms + (b - first_scene);
  body_begin_.assign(static_cast<std::size_t>(arms) + scene_.size() + 1, boxes);
  for (int b = boxes - 1; b >= 0; --b) body_begin_[box_body_[b]] = b;
  box_aabbs_.resize(boxes_.size());  // the arms' entries keep their last update()
  near_.assign(boxes_.size(), 0);
  body_aabbs_.resize(static_cast<std::size_t>(arms) + scene_.size());
  for (int b = first_scene; b < boxes; ++b) {
    box_aabbs_[b] = Aabb::of(boxes_[b].box);
    body_aabbs_[box_body_[b]] = box_aabbs_[b];
  }
  groups_.clear();
  pairs_.clear();
  const int bodies = static_cast<int>(body_aabbs_.size());
  for (int ba = 0; ba < bodies; ++ba) {
    for (int bb = ba; bb < bodies; ++bb) {
      PairGroup g{ba, bb, static_cast<int>(pairs_.size()), 0};
      for (int i = 0; i < boxes; ++i) {
        if (box_body_[i] != ba) continue;
        for (int j = 0; j < boxes; ++j)
          if (box_body_[j] == bb && (ba != bb || j > i) && pairSelected(i, j))
            pairs_.push_back({static_cast<std::uint16_t>(i), static_cast<std::uint16_t>(j)});
      }
      g.end = static_cast<int>(pairs_.size());
      if (g.end > g.begin) groups_.push_back(g);
    }
  }
}

bool SetUpCollisionModel::pairSelected(int box_a, int box_b) const {
  if (box_a == box_b) return false;
  const int arms = static_cast<int>(arms_.size());
  const int ba = box_body_[box_a], bb = box_body_[box_b];
  const bool scene_a = ba >= arms, scene_b = bb >= arms;
  if (scene_a && scene_b) return false;  // fixed objects
  if (scene_a || scene_b) {
    const int arm_box = scene_a ? box_b : box_a;
    const SceneObject& object = scene_[static_cast<std::size_t>((scene_a ? ba : bb) - arms)];
    const Arm& arm = arms_[box_body_[arm_box]];
    const bool instrument = arm.parts[static_cast<std::size_t>(arm_box - arm.first_box)].instrument();
    return !(instrument && object.body);
  }
  const Arm& arm_a = arms_[ba];
  const Arm& arm_b = arms_[bb];
  const PartShape& pa = arm_a.parts[static_cast<std::size_t>(box_a - arm_a.first_box)];
  const PartShape& pb = arm_b.parts[static_cast<std::size_t>(box_b - arm_b.first_box)];
  if (ba != bb) {
    if (!(pa.instrument() && pb.instrument())) return true;
    const bool wrist = pa.name == "wrist" || pb.name == "wrist";
    return rules_.instrument_vs_instrument && !(rules_.instrument_wrist_contacts && wrist);
  }
  if (!rules_.self_collision) return false;
  const int ra = arm_a.frame_rank[static_cast<std::size_t>(pa.frame)];
  const int rb = arm_a.frame_rank[static_cast<std::size_t>(pb.frame)];
  return std::abs(ra - rb) > 1;  // same or consecutive box-carrying frames: always in contact
}

TrackJoints SetUpCollisionModel::homeJoints() const {
  TrackJoints joints{};
  for (const Arm& a : arms_) joints[static_cast<std::size_t>(a.track_id - 1)] = kinematics::ArmJoints{a.home, {}};
  return joints;
}

// The arm's frames in the basis frame: robot links 0..6 by the DH recursion of DhChain::linkFrames (frame i =
// frame i-1 * Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), written out on the columns: Rz mixes columns 0 and 1,
// Rx columns 1 and 2), then the instrument frames of TrocarKinematics::instrumentFrames (trocar.hpp):
// I = F * E * Rz(roll) and L = I * Tz(l) * W0 * Rz(pitch), W0 = [e_z e_x e_y]. Tests hold both to the
// kinematics classes.
void SetUpCollisionModel::armFrames(const Arm& arm, const kinematics::ArmJoints& joints,
                                    std::array<Frame, kArmFrames>& frames) {
  Matrix3 r = arm.basis_T_base.linear();
  Vector3 p = arm.basis_T_base.translation();
  frames[0] = {r, p};
  for (std::size_t i = 0; i < arm.links.size(); ++i) {
    const DhLink& l = arm.links[i];
    const double theta = l.sign * joints.robot[static_cast<Eigen::Index>(i)] + l.offset_rad;
    const double ct = std::cos(theta), st = std::sin(theta);
    const Vector3 x = ct * r.col(0) + st * r.col(1);
    const Vector3 y = ct * r.col(1) - st * r.col(0);
    const Vector3 z = r.col(2);
    p += l.d_mm * z + l.a_mm * x;
    r.col(0) = x;
    r.col(1) = l.cos_alpha * y + l.sin_alpha * z;
    r.col(2) = l.cos_alpha * z - l.sin_alpha * y;
    frames[i + 1] = {r, p};
  }
  // Instrument base I: the flange tilted by E, turned by the roll about its z (the shaft axis).
  if (arm.tilted) r = r * arm.flange_R_instrument;
  const double cr = std::cos(joints.instrument.roll_rad), sr = std::sin(joints.instrument.roll_rad);
  const Vector3 ix = cr * r.col(0) + sr * r.col(1);
  const Vector3 iy = cr * r.col(1) - sr * r.col(0);
  r.col(0) = ix;
  r.col(1) = iy;
  frames[kInstrumentBaseFrame] = {r, p};
  // Wrist joint L at the shaft end: axes [z_I x_I y_I], turned by the pitch about the third (y_I).
  const double cp = std::cos(joints.instrument.pitch_rad), sp = std::sin(joints.instrument.pitch_rad);
  Frame& w = frames[kWristFrame];
  w.p = p + arm.shaft_length_mm * r.col(2);
  w.r.col(0) = cp * r.col(2) + sp * r.col(0);
  w.r.col(1) = cp * r.col(0) - sp * r.col(2);
  w.r.col(2) = r.col(1);
}

void SetUpCollisionModel::update(const TrackJoints& joints) {
  std::array<Frame, kArmFrames> frames;
  for (std::size_t a = 0; a < arms_.size(); ++a) {
    const Arm& arm = arms_[a];
    armFrames(arm, joints[static_cast<std::size_t>(arm.track_id - 1)], frames);
    Aabb& body = body_aabbs_[a];
    body = Aabb{};
    for (std::size_t i = 0; i < arm.parts.size(); ++i) {
      const PartShape& part = arm.parts[i];
      const std::size_t b = static_cast<std::size_t>(arm.first_box) + i;
      const Frame& f = frames[static_cast<std::size_t>(part.frame)];
      Obb& box = boxes_[b].box;
      box.center = f.r * part.frame_T_box.translation() + f.p;
      box.axes = arm.part_rotated[i] ? Matrix3(f.r * part.frame_T_box.linear()) : f.r;
      box.half = part.half_mm;
      box_aabbs_[b] = Aabb::of(box);
      body.extend(box_aabbs_[b]);
    }
  }
}

// Runs the broad phase and the OBB test over the selected pairs; on_hit(i, j) is called for each colliding
// pair and returns true to stop. Broad phase per group of two bodies: their AABBs, then each box against the
// other body's AABB (so that a pair is only looked at when both boxes are near the other body), then the two
// boxes' AABBs. Returns the number of OBB tests.
template <class OnHit>
int SetUpCollisionModel::narrowPhase(OnHit&& on_hit) {
  const double tol = rules_.tolerance_mm;
  int tested = 0;
  for (const PairGroup& g : groups_) {
    const bool two_bodies = g.body_a != g.body_b;
    if (two_bodies) {
      if (!body_aabbs_[g.body_a].overlaps(body_aabbs_[g.body_b], tol)) continue;
      for (int b = body_begin_[g.body_a]; b < body_begin_[g.body_a + 1]; ++b)
        near_[b] = box_aabbs_[b].overlaps(body_aabbs_[g.body_b], tol);
      for (int b = body_begin_[g.body_b]; b < body_begin_[g.body_b + 1]; ++b)
        near_[b] = box_aabbs_[b].overlaps(body_aabbs_[g.body_a], tol);
    }
    for (int k = g.begin; k < g.end; ++k) {
      const int i = pairs_[k][0], j = pairs_[k][1];
      if (two_bodies && !(near_[i] && near_[j])) continue;
      if (!box_aabbs_[i].overlaps(box_aabbs_[j], tol)) continue;
      ++tested;
      if (intersects(boxes_[i].box, boxes_[j].box, tol) && on_hit(i, j)) return tested;
    }
  }
  return tested;
}

void SetUpCollisionModel::check(const TrackJoints& joints, CollisionReport& report, bool separation) {
  update(joints);
  if (report.pairs.capacity() < pairs_.size()) report.pairs.reserve(pairs_.size());
  report.pairs.clear();
  report.min_separation_mm = std::numeric_limits<double>::infinity();
  report.closest = {};
  for (WorldBox& b : boxes_) b.colliding = false;
  report.tested_pairs = narrowPhase([&](int i, int j) {
    report.pairs.push_back(pairOf(i, j));
    boxes_[i].colliding = boxes_[j].colliding = true;
    return false;
  });
  if (!separation || pairs_.empty()) return;
  if (report.collision()) {
    report.min_separation_mm = 0.0;
    report.closest = report.pairs.front();
    return;
  }
  findMinSeparation(report);
}

CollisionReport SetUpCollisionModel::check(const TrackJoints& joints, bool separation) {
  CollisionReport report;
  check(joints, report, separation);
  return report;
}

bool SetUpCollisionModel::collides(const TrackJoints& joints) {
  update(joints);
  for (WorldBox& b : boxes_) b.colliding = false;
  bool hit = false;
  narrowPhase([&](int i, int j) {
    boxes_[i].colliding = boxes_[j].colliding = true;
    hit = true;
    return true;
  });
  return hit;
}

// Branch and bound over all selected pairs: the AABB distance of the bodies and of the boxes and the SAT gap
// are lower bounds of the exact distance, so a pair is only measured when it could beat the best so far.
void SetUpCollisionModel::findMinSeparation(CollisionReport& report) const {
  double best = std::numeric_limits<double>::infinity();
  for (const PairGroup& g : groups_) {
    if (g.body_a != g.body_b && body_aabbs_[g.body_a].distance(body_aabbs_[g.body_b]) >= best) continue;
    for (int k = g.begin; k < g.end; ++k) {
      const int i = pairs_[k][0], j = pairs_[k][1];
      if (box_aabbs_[i].distance(box_aabbs_[j]) >= best) continue;
      if (separatingGap(boxes_[i].box, boxes_[j].box) >= best) continue;
      const double d = collision::separation(boxes_[i].box, boxes_[j].box);
      if (d < best) {
        best = d;
        report.closest = pairOf(i, j);
      }
    }
  }
  report.min_separation_mm = best;
}

int SetUpCollisionModel::boxIndex(PartRef part) const {
  if (part.scene()) {
    const int first_scene = static_cast<int>(boxes_.size() - scene_.size());
    if (part.index < 0 || part.index >= static_cast<int>(scene_.size()))
      throw std::out_of_range("collision model: no scene object " + std::to_string(part.index));
    return first_scene + part.index;
  }
  for (const Arm& a : arms_) {
    if (a.track_id != part.track) continue;
    if (part.index < 0 || part.index >= static_cast<int>(a.parts.size()))
      throw std::out_of_range("collision model: track " + std::to_string(part.track) + " has no part " +
                              std::to_string(part.index));
    return a.first_box + part.index;
  }
  throw std::out_of_range("collision model: no track " + std::to_string(part.track));
}

const WorldBox& SetUpCollisionModel::worldBox(PartRef part) const { return boxes_[boxIndex(part)]; }

std::string SetUpCollisionModel::partName(PartRef part) const {
  const int b = boxIndex(part);
  if (part.scene()) return "scene." + scene_[static_cast<std::size_t>(part.index)].name;
  const Arm& arm = arms_[box_body_[b]];
  return arm.name + "." + arm.parts[static_cast<std::size_t>(part.index)].name;
}

bool SetUpCollisionModel::instrumentPart(PartRef part) const {
  const int b = boxIndex(part);
  if (part.scene()) return false;
  const Arm& arm = arms_[box_body_[b]];
  return arm.parts[static_cast<std::size_t>(part.index)].instrument();
}

bool SetUpCollisionModel::tested(PartRef a, PartRef b) const { return pairSelected(boxIndex(a), boxIndex(b)); }

}  // namespace aramis::collision
