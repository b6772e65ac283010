#pragma once
// Virtual rigid objects rendered to the masters (thesis 3.1.3, fig. 3.5; docs/teleop.md "Virtual contacts"): the
// scene's obstacles (oriented boxes in the basis frame) and the patient's surface (a plane: the tissue below the
// situs, set-up key `patient_surface`) push the driven instrument's tip out with the sigmoid contact profile
// kinematics::contactForce(penetration, hardness, max force) along the outward normal of the nearest face. Penetration
// is negative outside, so the force rises smoothly while the tip approaches (f(0) = 1/2); beyond `reach_mm`
// outside nothing is felt. A pure function of the tip position: the session adds it to the master's force.
#include <vector>

#include "aramis/collision/obb.hpp"
#include "aramis/model/setup.hpp"

namespace aramis::teleop {

struct VirtualContactParams {
  double hardness_per_mm = 0.8;  // a of the sigmoid (1/mm)
  double max_force_n = 3.0;      // the force deep inside
  double reach_mm = 8.0;         // no force farther than this outside an object
};

// How deep a point lies in an object (mm, negative outside) and the outward normal there (unit, basis frame).
struct Penetration {
  double depth_mm = -1e300;
  kinematics::Vector3 normal = kinematics::Vector3::UnitY();
};
Penetration penetration(const collision::Obb& box, const kinematics::Vector3& p);
Penetration penetration(const model::PatientSurface& surface, const kinematics::Vector3& p);

class VirtualContacts {
 public:
  VirtualContacts() = default;
  VirtualContacts(std::vector<collision::Obb> boxes, std::vector<model::PatientSurface> surfaces,
                  const VirtualContactParams& params);
  // The contact force on a tip at `tip_mm` (basis frame, N): the sum over the objects.
  kinematics::Vector3 force(const kinematics::Vector3& tip_mm) const;
  bool empty() const { return boxes_.empty() && surfaces_.empty(); }
  const VirtualContactParams& params() const { return params_; }

 private:
  kinematics::Vector3 push(const Penetration& p) const;
  std::vector<collision::Obb> boxes_;
  std::vector<model::PatientSurface> surfaces_;
  VirtualContactParams params_;
};

}  // namespace aramis::teleop
