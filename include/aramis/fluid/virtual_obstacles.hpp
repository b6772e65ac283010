#pragma once
// Virtual obstacles (thesis 5.7.5, docs/cli.md "vobs", docs/fluid.md): for every sub-cell sample of a fluid grid
// the tip of one track is placed there with the orientation of its scene pose, trocar and robot IK are
// solved and the arm is tested for collisions with the other arms (at their scene poses), the fixed scene
// and itself; samples inside a scene obstacle and unreachable samples count as colliding. A cell is an
// obstacle when any of its sub-cells is, then the neighbour rule (flag_grid.hpp) is applied.
//
// The per-sample computation is one kernel in binary32 arithmetic (shaders/vobs_kernel.glsl) shared by the
// two back ends: the CPU reference here (multi-threaded over sample rows) and the GLSL fragment-shader pass
// of aramis_osmesa (include/aramis/osmesa/vobs_osmesa.hpp). Both produce the same samples, bit for bit.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "aramis/collision/collision_model.hpp"
#include "aramis/fluid/flag_grid.hpp"
#include "aramis/fluid/grid_plane.hpp"
#include "aramis/fluid/row_pool.hpp"
#include "aramis/model/scene.hpp"

namespace aramis::fluid {

// A scene whose own poses cannot be solved (a track's scene pose unreachable or colliding set-up data).
class VobsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct VobsBranch {
  int shoulder = 0, elbow = 0, wrist_flip = 0;
};

// Which (moving part, other box) pairs the problem lists: all that the collision rules select, or only those
// whose bounding spheres come within reach of the part somewhere on the grid (the default; the same map,
// fewer tests: docs/fluid.md).
enum class VobsPairs { Reachable, AllSelected };

// Pairs (a part of the moving arm, another box) that the caller allows to touch (e.g. an instrument's wrist
// against another instrument where the task allows such contacts): not listed, so they never make an obstacle.
using VobsAllowedPair = std::function<bool(const collision::SetUpCollisionModel& model, const collision::PartRef& mine,
                                           const collision::PartRef& other)>;

// Everything the kernel reads, flattened into the float buffer of the layout in vobs_kernel.glsl.
class VirtualObstacleProblem {
 public:
  // plane.cells() cells per side, `sub` sub-cells per cell side. Throws VobsError when a scene pose of the
  // set-up cannot be solved, std::invalid_argument for bad sizes or a track that is not in the scene.
  VirtualObstacleProblem(const model::Scene& scene, int track, const GridPlane& plane, int sub,
                         VobsPairs pairs = VobsPairs::Reachable, const VobsAllowedPair& allowed = {});

  const std::vector<float>& data() const { return data_; }
  int cells() const { return cells_; }
  int sub() const { return sub_; }
  int samples() const { return cells_ * sub_; }  // per side: the map is samples() x samples()
  VobsBranch branch() const { return branch_; }
  int pairCount() const { return pairs_; }

 private:
  std::vector<float> data_;
  int cells_, sub_;
  VobsBranch branch_;
  int pairs_ = 0;
};

// Sample (a, b) at index b * samples + a; a along U, b along V; 1 = obstacle.
using SampleMap = std::vector<std::uint8_t>;

// The CPU reference back end (threads <= 1: the calling thread only); the pool's threads are started and
// joined by the call. The map does not depend on the thread count.
SampleMap computeSamplesCpu(const VirtualObstacleProblem& problem, int threads);
// The same on a pool that the caller keeps across maps.
SampleMap computeSamplesCpu(const VirtualObstacleProblem& problem, RowPool& pool);

// The CPU back end as an object that keeps its worker threads across maps (what the instantiator and the
// CLI hold, like osmesa::OsmesaVobs). One map at a time: compute() is not reentrant.
class CpuVobs {
 public:
  explicit CpuVobs(int threads = 0);  // 0: one per core
  SampleMap compute(const VirtualObstacleProblem& problem) { return computeSamplesCpu(problem, pool_); }
  int threads() const { return pool_.threads(); }

 private:
  RowPool pool_;
};
// One sample through the CPU kernel (tests, branch selection).
bool sampleObstacle(const VirtualObstacleProblem& problem, int a, int b);

// Cells from samples: a cell is an obstacle when any of its sub-cells is; then applyNeighbourRule().
FlagGrid obstacleCells(const SampleMap& samples, int cells, int sub);

}  // namespace aramis::fluid
