#pragma once
// Small scene-graph builders shared by the views. Every function returns a new
// node with reference count 0; the caller adds it to a group, which owns it.
// Lengths in mm.
#include <Inventor/SbColor.h>
#include <Inventor/SbVec3f.h>

#include "aramis/kinematics/frame.hpp"

class SoMaterial;
class SoSeparator;

namespace aramis::view {

SoMaterial* makeMaterial(const SbColor& diffuse, float shininess = 0.3f, float transparency = 0.0f);
// A cylinder of the given radius whose axis runs from `from` to `to`; empty
// separator when the points coincide.
SoSeparator* makeSegment(const SbVec3f& from, const SbVec3f& to, float radius_mm);
SoSeparator* makeSphere(const SbVec3f& center, float radius_mm);
// A box with its centre and orientation at frame_T_box.
SoSeparator* makeBox(const kinematics::Transform& frame_T_box, const kinematics::Vector3& half_extent_mm);

}  // namespace aramis::view
