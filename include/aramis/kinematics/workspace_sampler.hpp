#pragma once
// Samples of the surgical workspace that the default set-up must reach
// (docs/kinematics.md "The default set-up"): tip positions within a radius of the situs centre whose jaw
// axis x_V lies within a cone around the line from the port to the tip, with
// any roll about x_V. Used by the reach check, tests and benchmarks.
#include <random>

#include "aramis/kinematics/frame.hpp"

namespace aramis::kinematics {

struct WorkspaceSpec {
  Vector3 situs_center_mm = Vector3(0.0, 1050.0, 0.0);
  double radius_mm = 60.0;
  double cone_half_angle_rad = deg2rad(40.0);
};

class WorkspaceSampler {
 public:
  WorkspaceSampler(const WorkspaceSpec& spec, const Vector3& port_mm, std::uint64_t seed);
  // A tip pose (frame V in the basis frame). cone = false: x_V on the port line.
  Transform next(bool cone = true);

 private:
  Vector3 randomPointInBall();
  WorkspaceSpec spec_;
  Vector3 port_;
  std::mt19937_64 gen_;
};

}  // namespace aramis::kinematics
