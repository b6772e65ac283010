#pragma once
// Random but reachable scenes for the virtual-obstacle tests: tracks 1-3 at tip poses of the workspace the
// default set-up must reach (WorkspaceSampler), kept when every arm's IK solves and the set-up is collision
// free at those poses; a grid of size_mm (20 mm) centred at track 1's tip, its normal tilted at random;
// `obstacles` scene obstacles (spheres and boxes of 1-4 mm) scattered around the grid centre.
#include <optional>

#include "aramis/collision/collision_model.hpp"
#include "aramis/fluid/grid_plane.hpp"
#include "aramis/kinematics/workspace_sampler.hpp"
#include "aramis/model/scene.hpp"
#include "test_support.hpp"

namespace aramis::test {

struct VobsCase {
  model::Scene scene;
  fluid::GridPlane plane;
};

inline std::optional<VobsCase> randomVobsCase(Random& rnd, const model::SetUp& setup, int cells,
                                              double radius_mm = 30.0, int obstacles = 0, double size_mm = 20.0) {
  model::Scene scene;
  scene.file = "random-scene";
  scene.setup = setup;
  collision::TrackJoints joints;
  for (const model::Track& t : setup.tracks) joints[static_cast<std::size_t>(t.id - 1)] = {t.home, {}};
  for (int id = 1; id <= 3; ++id) {
    const model::Track& t = setup.track(id);
    kinematics::WorkspaceSpec spec;
    spec.situs_center_mm = setup.situs_center_mm;
    spec.radius_mm = radius_mm;
    spec.cone_half_angle_rad = kinematics::deg2rad(25.0);
    kinematics::WorkspaceSampler sampler(spec, t.port_mm, rnd.engine()());
    const kinematics::Transform tip = sampler.next(true);
    const kinematics::ArmSolution s = t.kinematics().solve(tip, {t.home, {}});
    if (!s.ok) return std::nullopt;
    joints[static_cast<std::size_t>(id - 1)] = s.joints;
    scene.tracks[id] = {id, tip, id != 2};
  }
  collision::SetUpCollisionModel model(setup);
  if (model.collides(joints)) return std::nullopt;
  const kinematics::Vector3 c = scene.tracks[1].basis_T_tip.translation();
  scene.thread_end_mm = scene.tracks[3].basis_T_tip.translation();
  kinematics::Vector3 n = kinematics::Vector3::UnitY() + 0.5 * rnd.unitVector();
  const kinematics::Vector3 u = n.cross(rnd.unitVector());
  const double spread = size_mm / 20.0;
  for (int k = 0; k < obstacles; ++k) {
    model::SceneObstacle o;
    o.type = rnd.uniform(0, 1) < 0.5 ? model::SceneObstacle::Type::Sphere : model::SceneObstacle::Type::Box;
    o.center_mm = c + spread * kinematics::Vector3(rnd.uniform(-6, 6), rnd.uniform(-2, 2), rnd.uniform(-6, 6));
    o.radius_mm = rnd.uniform(1, 4);
    o.half_mm = kinematics::Vector3(rnd.uniform(1, 4), rnd.uniform(1, 4), rnd.uniform(1, 4));
    o.orientation = rnd.rotation();
    scene.obstacles.push_back(o);
  }
  return VobsCase{scene, fluid::GridPlane(c, n, u, size_mm, cells)};
}

// `count` small fixed scene boxes (half extents 1-3 mm) added to the case's set-up within `spread_mm` of the
// grid centre, each kept only where the set-up stays collision free at the scene poses (the map tests the
// moving arm only): with them every arm part has more than 32 rule-selected pairs (the kernel's part records
// are split, virtual_obstacles.cpp), and the instrument parts collide with some of them on the grid.
inline void addSceneBoxes(Random& rnd, VobsCase& c, int count, double spread_mm = 12.0) {
  model::SetUp& setup = c.scene.setup;
  collision::TrackJoints joints;
  for (const model::Track& t : setup.tracks) joints[static_cast<std::size_t>(t.id - 1)] = {t.home, {}};
  for (const auto& [id, st] : c.scene.tracks)
    joints[static_cast<std::size_t>(id - 1)] =
        setup.track(id).kinematics().solve(st.basis_T_tip, {setup.track(id).home, {}}).joints;
  for (int added = 0, tries = 0; added < count && tries < 50 * count; ++tries) {
    model::SceneBox b;
    b.name = "clutter-" + std::to_string(added);
    b.basis_T_box.linear() = rnd.rotation().toRotationMatrix();
    b.basis_T_box.translation() =
        c.plane.centre() + kinematics::Vector3(rnd.uniform(-spread_mm, spread_mm), rnd.uniform(-spread_mm, spread_mm),
                                               rnd.uniform(-spread_mm, spread_mm));
    b.half_extent_mm = kinematics::Vector3(rnd.uniform(1, 3), rnd.uniform(1, 3), rnd.uniform(1, 3));
    setup.scene.push_back(b);
    if (collision::SetUpCollisionModel(setup).collides(joints))
      setup.scene.pop_back();
    else
      ++added;
  }
}

}  // namespace aramis::test
