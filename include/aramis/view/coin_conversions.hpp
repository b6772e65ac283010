#pragma once
// Conversions between the kinematics types (Eigen, double, column vectors) and
// Coin3D's (float, row vectors). Coin's SbMatrix multiplies row vectors from the
// left (p' = p * M), so it is the transpose of Eigen's homogeneous matrix: the
// translation sits in row 3, not in column 3.
#include <Inventor/SbColor.h>
#include <Inventor/SbMatrix.h>
#include <Inventor/SbRotation.h>
#include <Inventor/SbVec3f.h>
#include <string>

#include "aramis/kinematics/frame.hpp"

namespace aramis::view {

SbMatrix toSbMatrix(const kinematics::Transform& a_T_b);
kinematics::Transform toTransform(const SbMatrix& m);
SbVec3f toSbVec3f(const kinematics::Vector3& v);
kinematics::Vector3 toVector3(const SbVec3f& v);
SbRotation toSbRotation(const kinematics::Matrix3& rotation);

// "#rrggbb" (set-up and style files) to a Coin colour; throws std::invalid_argument.
SbColor parseColor(const std::string& hex_rgb);

}  // namespace aramis::view
