#include "aramis/control/scene_gate.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace aramis::control {

namespace {

// Centre (3), axes (9, column-major: Eigen's own order) and half extents (3).
void packBox(const collision::Obb& box, std::array<double, 15>& g) {
  Eigen::Map<kinematics::Vector3>(g.data()) = box.center;
  Eigen::Map<kinematics::Matrix3>(g.data() + 3) = box.axes;
  Eigen::Map<kinematics::Vector3>(g.data() + 12) = box.half;
}

collision::Obb unpackBox(const std::array<double, 15>& g) {
  collision::Obb box;
  box.center = Eigen::Map<const kinematics::Vector3>(g.data());
  box.axes = Eigen::Map<const kinematics::Matrix3>(g.data() + 3);
  box.half = Eigen::Map<const kinematics::Vector3>(g.data() + 12);
  return box;
}

}  // namespace

// ---- SceneObstacleBoard ----

// The objects as they fit the board: beyond its capacity the last slot holds the box around the rest.
std::vector<collision::SceneObject> SceneObstacleBoard::fitted(const std::vector<collision::SceneObject>& objects) {
  if (objects.size() <= kCapacity) return objects;
  std::vector<collision::SceneObject> out(objects.begin(), objects.begin() + (kCapacity - 1));
  collision::Aabb rest;
  for (std::size_t i = kCapacity - 1; i < objects.size(); ++i) rest.extend(objects[i].box);
  collision::Obb merged;
  merged.center = 0.5 * (rest.min + rest.max);
  merged.half = 0.5 * (rest.max - rest.min);
  out.push_back({"merged", merged});
  return out;
}

void SceneObstacleBoard::publish(const std::vector<collision::SceneObject>& objects) {
  const std::vector<collision::SceneObject> fit = fitted(objects);
  auto snapshot = std::make_unique<Snapshot>();  // ~10 kB: not on the GUI thread's stack
  snapshot->count = static_cast<std::uint32_t>(fit.size());
  for (std::size_t i = 0; i < fit.size(); ++i) {
    scene_gate_detail::Box& b = snapshot->boxes[i];
    packBox(fit[i].box, b.geometry);
    const std::size_t n = std::min(fit[i].name.size(), kNameLength);
    std::copy_n(fit[i].name.begin(), n, b.name.begin());
  }
  snapshot_.store(*snapshot);
}

bool SceneObstacleBoard::tryRead(std::vector<collision::SceneObject>& out, std::uint64_t& version) const {
  const std::uint64_t v = snapshot_.version();  // before the load: a newer snapshot only means one more read later
  auto snapshot = std::make_unique<Snapshot>();
  if (!snapshot_.tryLoad(*snapshot)) return false;
  out.clear();
  const std::size_t count = std::min<std::size_t>(snapshot->count, kCapacity);
  for (std::size_t i = 0; i < count; ++i) {
    const scene_gate_detail::Box& b = snapshot->boxes[i];
    out.push_back({std::string(b.name.data()), unpackBox(b.geometry)});
  }
  version = v;
  return true;
}

// ---- SceneCollisionGate ----

SceneCollisionGate::SceneCollisionGate(std::shared_ptr<const model::SetUp> setup,
                                       std::shared_ptr<const SceneObstacleBoard> board, collision::CollisionRules rules)
    : setup_(std::move(setup)), board_(std::move(board)), rules_(std::move(rules)) {
  if (!setup_ || !board_) throw std::invalid_argument("SceneCollisionGate: no set-up or no board");
  gate_ = std::make_unique<CollisionGate>(*setup_, rules_);
  refresh();
}

void SceneCollisionGate::refresh() {
  if (board_->version() == seen_) return;
  std::vector<collision::SceneObject> objects;
  std::uint64_t version = 0;
  if (!board_->tryRead(objects, version)) return;  // overlapped by publications: next cycle
  gate_ = std::make_unique<CollisionGate>(collision::withSceneObjects(*setup_, objects), rules_);
  gate_->allowInstrumentContacts(contacts_);
  objects_ = std::move(objects);
  seen_ = version;
}

std::string SceneCollisionGate::check(const collision::TrackJoints& commanded) {
  refresh();
  return gate_->check(commanded);
}

GateFactory sceneCollisionGates(const model::SetUp& setup, std::shared_ptr<const SceneObstacleBoard> board,
                                collision::CollisionRules rules) {
  auto shared = std::make_shared<const model::SetUp>(setup);
  return [shared, board = std::move(board), rules = std::move(rules)] {
    return std::make_unique<SceneCollisionGate>(shared, board, rules);
  };
}

}  // namespace aramis::control
