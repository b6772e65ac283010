#include "aramis/teleop/virtual_contacts.hpp"

#include <cmath>
#include <stdexcept>

#include "aramis/kinematics/phantom.hpp"

namespace aramis::teleop {

// Inside: the face nearest to the point (depth = its distance, normal = that face's). Outside: the distance to
// the box's closest point (negative) along the direction from it to the point.
Penetration penetration(const collision::Obb& box, const kinematics::Vector3& p) {
  const kinematics::Vector3 local = box.axes.transpose() * (p - box.center);
  const kinematics::Vector3 outside = (local.cwiseAbs() - box.half).cwiseMax(0.0);
  Penetration out;
  if (outside.norm() > 0.0) {
    const kinematics::Vector3 closest = local.cwiseMax(-box.half).cwiseMin(box.half);
    out.depth_mm = -outside.norm();
    out.normal = box.axes * (local - closest).normalized();
    return out;
  }
  int face = 0;
  const kinematics::Vector3 room = box.half - local.cwiseAbs();
  room.minCoeff(&face);
  out.depth_mm = room[face];
  out.normal = box.axes.col(face) * (local[face] < 0.0 ? -1.0 : 1.0);
  return out;
}

Penetration penetration(const model::PatientSurface& surface, const kinematics::Vector3& p) {
  return {-(p - surface.point_mm).dot(surface.normal), surface.normal};
}

VirtualContacts::VirtualContacts(std::vector<collision::Obb> boxes, std::vector<model::PatientSurface> surfaces,
                                 const VirtualContactParams& params)
    : boxes_(std::move(boxes)), surfaces_(std::move(surfaces)), params_(params) {
  if (!(params.hardness_per_mm > 0.0 && params.max_force_n >= 0.0 && params.reach_mm >= 0.0))
    throw std::invalid_argument("virtual contacts: hardness must be positive, force and reach not negative");
}

kinematics::Vector3 VirtualContacts::push(const Penetration& p) const {
  if (!(p.depth_mm >= -params_.reach_mm)) return kinematics::Vector3::Zero();
  return kinematics::contactForce(p.depth_mm, params_.hardness_per_mm, params_.max_force_n) * p.normal;
}

kinematics::Vector3 VirtualContacts::force(const kinematics::Vector3& tip_mm) const {
  kinematics::Vector3 f = kinematics::Vector3::Zero();
  for (const collision::Obb& b : boxes_) f += push(penetration(b, tip_mm));
  for (const model::PatientSurface& s : surfaces_) f += push(penetration(s, tip_mm));
  return f;
}

}  // namespace aramis::teleop
