#include "aramis/view/so_primitives.hpp"

#include <Inventor/nodes/SoCube.h>
#include <Inventor/nodes/SoCylinder.h>
#include <Inventor/nodes/SoMaterial.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoSphere.h>
#include <Inventor/nodes/SoTransform.h>

#include "aramis/view/coin_conversions.hpp"

namespace aramis::view {

SoMaterial* makeMaterial(const SbColor& diffuse, float shininess, float transparency) {
  auto* material = new SoMaterial;
  material->diffuseColor = diffuse;
  material->ambientColor = diffuse * 0.35f;
  material->specularColor = SbColor(0.35f, 0.35f, 0.35f) * shininess;
  material->shininess = shininess;
  material->transparency = transparency;
  return material;
}

SoSeparator* makeSegment(const SbVec3f& from, const SbVec3f& to, float radius_mm) {
  auto* segment = new SoSeparator;
  const SbVec3f axis = to - from;
  const float length = axis.length();
  if (length <= 1e-6f) return segment;
  auto* place = new SoTransform;
  place->translation = (from + to) * 0.5f;
  place->rotation = SbRotation(SbVec3f(0.0f, 1.0f, 0.0f), axis);  // SoCylinder runs along y
  auto* cylinder = new SoCylinder;
  cylinder->radius = radius_mm;
  cylinder->height = length;
  segment->addChild(place);
  segment->addChild(cylinder);
  return segment;
}

SoSeparator* makeSphere(const SbVec3f& center, float radius_mm) {
  auto* group = new SoSeparator;
  auto* place = new SoTransform;
  place->translation = center;
  auto* sphere = new SoSphere;
  sphere->radius = radius_mm;
  group->addChild(place);
  group->addChild(sphere);
  return group;
}

SoSeparator* makeBox(const kinematics::Transform& frame_T_box, const kinematics::Vector3& half_extent_mm) {
  auto* group = new SoSeparator;
  auto* place = new SoTransform;
  place->translation = toSbVec3f(frame_T_box.translation());
  place->rotation = toSbRotation(frame_T_box.linear());
  auto* cube = new SoCube;
  cube->width = static_cast<float>(2.0 * half_extent_mm.x());
  cube->height = static_cast<float>(2.0 * half_extent_mm.y());
  cube->depth = static_cast<float>(2.0 * half_extent_mm.z());
  group->addChild(place);
  group->addChild(cube);
  return group;
}

}  // namespace aramis::view
