#include "aramis/view/coin_conversions.hpp"

#include <cctype>
#include <stdexcept>

namespace aramis::view {

SbMatrix toSbMatrix(const kinematics::Transform& a_T_b) {
  const Eigen::Matrix4d& m = a_T_b.matrix();
  SbMatrix s;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) s[c][r] = static_cast<float>(m(r, c));  // transpose: row-vector convention
  }
  return s;
}

kinematics::Transform toTransform(const SbMatrix& s) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = static_cast<double>(s[c][r]);
  }
  kinematics::Transform t = kinematics::Transform::Identity();
  t.linear() = m.topLeftCorner<3, 3>();
  t.translation() = m.topRightCorner<3, 1>();
  return t;
}

SbVec3f toSbVec3f(const kinematics::Vector3& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

kinematics::Vector3 toVector3(const SbVec3f& v) {
  return {static_cast<double>(v[0]), static_cast<double>(v[1]), static_cast<double>(v[2])};
}

SbRotation toSbRotation(const kinematics::Matrix3& rotation) {
  const kinematics::Quaternion q(rotation);
  // SbRotation takes (x, y, z, w).
  return {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()), static_cast<float>(q.w())};
}

SbColor parseColor(const std::string& hex_rgb) {
  const bool well_formed = hex_rgb.size() == 7 && hex_rgb[0] == '#' &&
                           hex_rgb.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos;
  if (!well_formed) throw std::invalid_argument("colour '" + hex_rgb + "' is not of the form #rrggbb");
  const auto channel = [&](std::size_t at) {
    return static_cast<float>(std::stoi(hex_rgb.substr(at, 2), nullptr, 16)) / 255.0f;
  };
  return {channel(1), channel(3), channel(5)};
}

}  // namespace aramis::view
