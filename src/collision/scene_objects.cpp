#include "aramis/collision/scene_objects.hpp"

#include <utility>

namespace aramis::collision {

namespace {

// A proper rotation whose axes are those of the QR decomposition of `a` (Householder: orthogonal also when `a`
// is singular, e.g. an object scaled to zero along an axis).
Matrix3 rotationOfQr(const Matrix3& a) {
  Matrix3 q = a.householderQr().householderQ();
  if (q.determinant() < 0.0) q.col(2) = -q.col(2);
  return q;
}

}  // namespace

Obb mappedBox(const Eigen::Affine3d& basis_A_local, const Vector3& lo, const Vector3& hi) {
  const Matrix3 a = basis_A_local.linear();
  const Vector3 half_local = (0.5 * (hi - lo)).cwiseMax(0.0);
  const Vector3 centre_local = 0.5 * (lo + hi);
  Obb box;
  box.axes = rotationOfQr(a);
  box.half = (box.axes.transpose() * a).cwiseAbs() * half_local;
  box.center = basis_A_local * centre_local;
  return box;
}

bool SceneObjects::assign(std::vector<SceneObject> objects) {
  if (objects == objects_) return false;
  objects_ = std::move(objects);
  ++revision_;
  return true;
}

model::SetUp withSceneObjects(model::SetUp setup, const std::vector<SceneObject>& objects) {
  for (const SceneObject& o : objects) {
    model::SceneBox& box = setup.scene.emplace_back();
    box.name = o.name;
    box.basis_T_box = kinematics::makeTransform(o.box.axes, o.box.center);
    box.half_extent_mm = o.box.half;
  }
  return setup;
}

std::vector<model::SceneObstacle> sceneObstacles(const std::vector<SceneObject>& objects) {
  std::vector<model::SceneObstacle> out;
  out.reserve(objects.size());
  for (const SceneObject& o : objects) {
    model::SceneObstacle& obstacle = out.emplace_back();
    obstacle.type = model::SceneObstacle::Type::Box;
    obstacle.center_mm = o.box.center;
    obstacle.half_mm = o.box.half;
    obstacle.orientation = kinematics::Quaternion(o.box.axes).normalized();
    obstacle.radius_mm = 0.0;
  }
  return out;
}

}  // namespace aramis::collision
