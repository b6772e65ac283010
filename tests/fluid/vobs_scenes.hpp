#pragma once
// Random but reachable scenes for the virtual-obstacle tests: tracks 1-3 at tip poses of the workspace the
// default set-up must reach (WorkspaceSampler), kept when every arm's IK solves and the set-up is collision
// free at those poses; a grid of size_mm (20 mm) centred at track 1's tip, its normal tilted at random;
// `obstacles` scene obstacles (spheres and boxes of 1-4 mm) scattered around the grid centre.
#include <optional>

#include "../unit/test_support.hpp"
#include "aramis/collision/collision_model.hpp"
#include "aramis/fluid/grid_plane.hpp"
#include "aramis/kinematics/workspace_sampler.hpp"
#include "aramis/model/scene.hpp"

namespace aramis::test {

struct VobsCase {
  Scene scene;
  fluid::GridPlane plane;
};

inline std::optional<VobsCase> randomVobsCase(Random& rnd, const SetUp& setup, int cells, double radius_mm = 30.0,
                                              int obstacles = 0, double size_mm = 20.0) {
  Scene scene;
  scene.file = "random-scene";
  scene.setup = setup;
  collision::TrackJoints joints;
  for (const Track& t : setup.tracks) joints[static_cast<std::size_t>(t.id - 1)] = {t.home, {}};
  for (int id = 1; id <= 3; ++id) {
    const Track& t = setup.track(id);
    kin::WorkspaceSpec spec;
    spec.situs_center_mm = setup.situs_center_mm;
    spec.radius_mm = radius_mm;
    spec.cone_half_angle_rad = kin::deg2rad(25.0);
    kin::WorkspaceSampler sampler(spec, t.port_mm, rnd.engine()());
    const kin::Transform tip = sampler.next(true);
    const kin::ArmSolution s = t.kinematics().solve(tip, {t.home, {}});
    if (!s.ok) return std::nullopt;
    joints[static_cast<std::size_t>(id - 1)] = s.joints;
    scene.tracks[id] = {id, tip, id != 2};
  }
  collision::SetupCollisionModel model(setup);
  if (model.collides(joints)) return std::nullopt;
  const kin::Vector3 c = scene.tracks[1].basis_T_tip.translation();
  scene.thread_end_mm = scene.tracks[3].basis_T_tip.translation();
  kin::Vector3 n = kin::Vector3::UnitY() + 0.5 * rnd.unitVector();
  const kin::Vector3 u = n.cross(rnd.unitVector());
  const double spread = size_mm / 20.0;
  for (int k = 0; k < obstacles; ++k) {
    SceneObstacle o;
    o.type = rnd.uniform(0, 1) < 0.5 ? SceneObstacle::Type::Sphere : SceneObstacle::Type::Box;
    o.center_mm = c + spread * kin::Vector3(rnd.uniform(-6, 6), rnd.uniform(-2, 2), rnd.uniform(-6, 6));
    o.radius_mm = rnd.uniform(1, 4);
    o.half_mm = kin::Vector3(rnd.uniform(1, 4), rnd.uniform(1, 4), rnd.uniform(1, 4));
    o.orientation = rnd.rotation();
    scene.obstacles.push_back(o);
  }
  return VobsCase{scene, fluid::GridPlane(c, n, u, size_mm, cells)};
}

}  // namespace aramis::test
