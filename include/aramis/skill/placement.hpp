#pragma once
// Placements of a learned task in a set-up (thesis 6.2: the knot tied at new places): where a researcher lays
// the patient. A placement is a task frame in the basis (events.hpp taskFrame: x from the first learned track's
// start towards the second's, y towards basis up). It starts from the task as the demonstration lay, where the
// demonstration was made on this set-up (its recorded starts reachable), else from the situs placement (x along
// the set-up's situs_task_x, the task's centre at the situs centre); then it is tilted by up to `tilt_max_deg` about a
// random axis through the centre and shifted by up to `shift_max_mm` (the frame's y is orthogonalised towards up again,
// as apply rebuilds it from the tips). Its scene is the demonstration's initial condition (every track's tip pose and
// grip in the demonstration's own task frame) carried into that frame, so where and how the demonstration was recorded
// does not matter. Drawn placements whose initial tips a track cannot reach are drawn again. Obstacles, where asked
// for, sit on a learned 2d primitive's path (between 30 and 60 % of it, 6 mm or more from the ends of every 2d
// primitive and every learned tasklet start and end), alternately a sphere of 2 mm radius and a cube of 1.5 mm half
// extent.
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "aramis/io/trajectory_csv.hpp"
#include "aramis/model/scene.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/skill/task.hpp"

namespace aramis::skill {

// A demonstration's initial condition in its own task frame.
struct TaskStart {
  std::map<int, Eigen::Isometry3d> task_T_tip;  // per track of the recording
  std::map<int, bool> grip_closed;
  std::vector<int> along_port;  // tracks placed with the jaws along their port-to-tip line (programmed ones)
  // Where the demonstration was recorded: its own task frame in the basis, and whether the set-up's arms reach
  // every track's recorded start (a demonstration made on this set-up), so that it can be placed as it lay.
  Eigen::Isometry3d recorded_basis_T_task = Eigen::Isometry3d::Identity();
  bool recorded_reachable = false;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // task frame: the middle of the learned geometry's extent
};

// Throws std::invalid_argument naming the reason when the demonstration does not prepare (events.hpp prepare).
// Learned tracks start where their motion starts (where learning took the task frame from), programmed ones at
// their first sample with the jaws along the port-to-tip line (the middle of the wrist's range).
TaskStart taskStartOf(const Task& task, const io::Recording& demo, const nlohmann::json& knowledge,
                      const model::SetUp& setup);

enum class PlacementObstacles { kNone, kAlternate, kAll };
// What a placement moves from: the situs placement; the task as the demonstration lay (its own task frame, where
// it was recorded); or (kAuto) the demonstration's where the set-up reaches its recorded start, else the situs.
enum class PlacementBase { kAuto, kSitus, kDemonstration };

struct PlacementOptions {
  double tilt_max_deg = 20.0;                                     // 0 .. 90
  double shift_max_mm = 25.0;                                     // 0 .. 200
  PlacementObstacles obstacles = PlacementObstacles::kAlternate;  // kAlternate: placements 1, 3, 5, ...
  PlacementBase base = PlacementBase::kAuto;
  int max_draws = 50;  // per placement, until every start is reachable
};

struct Placement {
  int index = 0;
  Eigen::Isometry3d basis_T_task = Eigen::Isometry3d::Identity();
  Eigen::Vector3d tilt_axis = Eigen::Vector3d::UnitX();
  double tilt_deg = 0.0;
  Eigen::Vector3d shift_mm = Eigen::Vector3d::Zero();
  int draws = 0;                    // how many draws it took
  bool from_demonstration = false;  // moved from where the demonstration lay (else from the situs placement)
  model::Scene scene;
};

// The placement without tilt and shift: x along setup.situs_task_x, task_centre at setup.situs_center_mm.
Eigen::Isometry3d situsPlacement(const model::SetUp& setup, const Eigen::Vector3d& task_centre);
// The scene of `start` in the task frame `basis_T_task` (no obstacles; the thread end at track 3's tip when the
// recording has a track 3, else at the situs centre).
model::Scene sceneAt(const TaskStart& start, const model::SetUp& setup, const Eigen::Isometry3d& basis_T_task);

class PlacementDrawer {
 public:
  // Throws std::invalid_argument for options out of range.
  PlacementDrawer(const nlohmann::json& knowledge, TaskStart start, model::SetUp setup, PlacementOptions options,
                  std::uint64_t seed);
  // Placement i (0, 1, 2, ... in order; the same seed gives the same sequence). Throws std::runtime_error when
  // `max_draws` draws give no reachable start.
  Placement next();

 private:
  bool reachable(const model::Scene& scene) const;
  Eigen::Isometry3d base(bool& from_demonstration) const;
  void addObstacle(Placement& p);

  nlohmann::json knowledge_;
  TaskStart start_;
  model::SetUp setup_;
  PlacementOptions options_;
  std::mt19937_64 rng_;
  int index_ = 0;
};

// A learned 2d primitive (a knowledge tasklet with "plane" and "path2d") as points in the task frame.
std::vector<Eigen::Vector3d> learnedPath2d(const nlohmann::json& tasklet);

// SCENE.json (docs/formats/scene.md) of a scene: tracks, thread end, obstacles.
nlohmann::ordered_json sceneJson(const model::Scene& scene);

}  // namespace aramis::skill
