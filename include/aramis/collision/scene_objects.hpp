#pragma once
// The objects a user places in the scene (the GUI's scene browser, docs/gui.md "Scene browser") as
// collision obstacles: named oriented boxes in the basis frame. Every check built from a SetUp sees them through
// withSceneObjects(): they join the set-up's fixed scene boxes, so robot links and instruments are tested against
// them by the rules of collision_model.hpp (docs/collision.md "Scene objects"). The skill instantiation also gets
// them through sceneObstacles(): regions no instrument tip may enter (docs/formats/scene.md, key `obstacles`).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "aramis/collision/obb.hpp"
#include "aramis/model/scene.hpp"
#include "aramis/model/setup.hpp"

namespace aramis::collision {

struct SceneObject {
  std::string name;  // "cube_1": the scene browser's name of the object
  Obb box;           // basis frame, mm
  friend bool operator==(const SceneObject& a, const SceneObject& b) {
    return a.name == b.name && a.box.center == b.box.center && a.box.axes == b.box.axes && a.box.half == b.box.half;
  }
};

// The OBB around the image of the local box [lo, hi] (an object's bounding box in its own frame) under an affine
// map (its accumulated transform: rotation, translation and any scale or shear). With the linear part A = QR
// (Q a rotation, R = Q^T A) the OBB has the axes of Q, its centre at the image of the local centre and half
// extents |R| h (h the local half extents, |R| element-wise): the smallest box with these axes that holds the
// image parallelepiped. It is the image itself when A is a rotation times an axis-aligned scale (the
// SoTransform of a browser object without scale orientation), conservative for a sheared map. A local box
// with lo > hi along an axis counts as flat there (half extent 0).
Obb mappedBox(const Eigen::Affine3d& basis_A_local, const Vector3& lo, const Vector3& hi);

// The current objects and a revision that grows with every change: the views and checks compare revisions to
// see whether they must rebuild their collision models. Not thread-safe (the GUI thread owns it; the robot
// threads get their copies through control::SceneObstacleBoard).
class SceneObjects {
 public:
  // Replaces the objects; false (revision unchanged) when they equal the current ones.
  bool assign(std::vector<SceneObject> objects);
  const std::vector<SceneObject>& objects() const { return objects_; }
  std::uint64_t revision() const { return revision_; }

 private:
  std::vector<SceneObject> objects_;
  std::uint64_t revision_ = 0;
};

// The set-up with the objects appended to its fixed scene (one SceneBox each, named as the object).
model::SetUp withSceneObjects(model::SetUp setup, const std::vector<SceneObject>& objects);
// The objects as box obstacles of a skill scene (centre, half extents and orientation of each OBB).
std::vector<model::SceneObstacle> sceneObstacles(const std::vector<SceneObject>& objects);

}  // namespace aramis::collision
