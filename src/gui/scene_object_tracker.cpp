#include "scene_object_tracker.hpp"

#include <string>

#include <Inventor/SbViewportRegion.h>
#include <Inventor/SbXfBox3f.h>
#include <Inventor/SoPath.h>
#include <Inventor/actions/SoGetBoundingBoxAction.h>
#include <Inventor/actions/SoSearchAction.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoSwitch.h>
#include <Inventor/nodes/SoTransformation.h>
#include <Inventor/sensors/SoNodeSensor.h>

namespace aramis::gui {

namespace {

// A group only holding groups and transformations: its children are the objects (see the header).
bool pureGroup(SoNode* node) {
  if (!node->isOfType(SoGroup::getClassTypeId()) || node->isOfType(SoSwitch::getClassTypeId())) return false;
  auto* group = static_cast<SoGroup*>(node);
  for (int i = 0; i < group->getNumChildren(); ++i) {
    SoNode* child = group->getChild(i);
    if (!child->isOfType(SoGroup::getClassTypeId()) && !child->isOfType(SoTransformation::getClassTypeId()))
      return false;
  }
  return true;
}

// Coin's row-vector matrix (p' = p M) as an Eigen affine map.
Eigen::Affine3d affineOf(const SbMatrix& m) {
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) a.linear()(r, c) = static_cast<double>(m[c][r]);
    a.translation()[r] = static_cast<double>(m[3][r]);
  }
  return a;
}

// The oriented box of the object at the tail of `path`; false when it has no geometry.
bool boxAt(SoPath* path, collision::Obb& box) {
  SoGetBoundingBoxAction action{SbViewportRegion()};
  action.apply(path);
  const SbXfBox3f& xf = action.getXfBoundingBox();
  if (xf.isEmpty()) return false;
  float x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0, z1 = 0;
  xf.getBounds(x0, y0, z0, x1, y1, z1);
  const auto d = [](float v) { return static_cast<double>(v); };
  box = collision::mappedBox(affineOf(xf.getTransform()), kinematics::Vector3(d(x0), d(y0), d(z0)),
                             kinematics::Vector3(d(x1), d(y1), d(z1)));
  return true;
}

std::string objectName(SoNode* node, std::size_t index) {
  const SbName name = node->getName();
  if (name.getLength() > 0) return name.getString();
  return std::string(node->getTypeId().getName().getString()) + "_" + std::to_string(index);
}

// Appends the objects below the path's tail (a pure group) or the tail itself.
void collectAt(SoPath* path, std::vector<collision::SceneObject>& out) {
  SoNode* node = path->getTail();
  if (pureGroup(node)) {
    auto* group = static_cast<SoGroup*>(node);
    for (int i = 0; i < group->getNumChildren(); ++i) {
      if (group->getChild(i)->isOfType(SoTransformation::getClassTypeId())) continue;
      path->append(i);
      collectAt(path, out);
      path->truncate(path->getLength() - 1);
    }
    return;
  }
  collision::Obb box;
  if (boxAt(path, box)) out.push_back({objectName(node, out.size()), box});
}

}  // namespace

SceneObjectTracker::SceneObjectTracker(SoNode* root, SoSeparator* editable)
    : root_(root), editable_(editable), sensor_(new SoNodeSensor(&SceneObjectTracker::changedCB, this)) {
  root_->ref();
  editable_->ref();
  sensor_->attach(editable_);
  objects_.assign(collect());
}

SceneObjectTracker::~SceneObjectTracker() {
  sensor_->detach();
  delete sensor_;
  editable_->unref();
  root_->unref();
}

void SceneObjectTracker::changedCB(void* self, SoSensor* /*sensor*/) {
  static_cast<SceneObjectTracker*>(self)->refresh();
}

bool SceneObjectTracker::refresh() {
  if (!objects_.assign(collect())) return false;
  if (on_change_) on_change_(objects_);
  return true;
}

std::vector<collision::SceneObject> SceneObjectTracker::collect() const {
  std::vector<collision::SceneObject> out;
  SoSearchAction search;
  search.setNode(editable_);
  search.setInterest(SoSearchAction::FIRST);
  search.apply(root_);
  SoPath* found = search.getPath();
  if (found == nullptr) return out;
  SoPath* path = found->copy();
  path->ref();
  for (int i = 0; i < editable_->getNumChildren(); ++i) {
    path->append(i);
    collectAt(path, out);
    path->truncate(path->getLength() - 1);
  }
  path->unref();
  return out;
}

}  // namespace aramis::gui
