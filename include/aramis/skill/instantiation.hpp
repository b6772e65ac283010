#pragma once
// Instantiation of a learned task in a new scene (thesis 5.7.4-5.7.6, 5.8; docs/skill.md "Instantiation"): the task
// frame is rebuilt from the scene's initial poses, every tasklet is instantiated by its type (linear, force-controlled,
// synchronized, 2d by the fluid, and the programmed tasklets of non-learned tracks), the tracks are
// synchronized by the task's relations with waiting times, the whole skill is sampled at the robot cycle and
// checked (IK, joint and Cartesian speed limits, collisions, scene obstacles) before it is offered. Where no safe
// instantiation exists the result is a refusal that names the track, the tasklet and what failed.
//
// Everything task specific comes from the task file: tasklet types, relations and tracks from the task itself,
// the instantiation settings and the programmed assistant tasklets from its "apply" keys (docs/formats/task.md).
#include <Eigen/Geometry>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "aramis/fluid/flag_grid.hpp"
#include "aramis/fluid/grid_plane.hpp"
#include "aramis/fluid/virtual_obstacles.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/model/scene.hpp"
#include "aramis/skill/task.hpp"

namespace aramis::skill {

// A programmed tasklet's parameters (tasklet key "apply").
struct ProgrammedSettings {
  double duration_s = 0.5;               // force strain / release: how long it takes
  double pull_mm = 3.0;                  // force strain: how far it may pull at most
  int away_from_track = 0;               // force strain: pull away from this track's initial tip (0: along -y of V)
  std::optional<TaskletRef> target_end;  // linear: go to where this tasklet ends
  Eigen::Vector3d offset_mm = Eigen::Vector3d::Zero();  // added to the target, task frame
  double speed_mm_s = 20.0;                             // linear: mean speed
  double withdraw_mm = 0.0;  // release: once open, the tip withdraws this far along the line to its port
};

// The task file's instantiation settings (top-level key "apply" and per-tasklet "apply").
struct InstantiationSettings {
  int cells = 50;                      // fluid grid cells per side (thesis 5.7.5: 50)
  int sub = 5;                         // virtual-obstacle sub-cells per cell side (5)
  double grid_margin_mm = 12.0;        // free border of the fluid grid around the learned path
  double obstacle_clearance_mm = 1.0;  // scene obstacles grow by this when they become obstacle cells
  double fluid_speed_cells_s = 10.0;   // the fluid is stirred at most this fast (mean); the trace is re-timed
  std::vector<double> detour_clearances_cells = {1.0, 2.0, 3.0};  // the stirring detours tried, in this order
  double link_speed_mm_s = 20.0;                                  // straight link moves (into a 2d or sync primitive)
  double link_tolerance_mm = 0.05;                                // gaps below this need no link move
  double elongation = 0.25;               // force-controlled pull: planned beyond the learned end by this fraction
  double cycle_s = 0.0;                   // output sample period; 0: the shortest robot cycle of the set-up
  bool instrument_contacts = false;       // an instrument's wrist may touch another instrument (thread round a jaw)
  int threads = 0;                        // workers of the virtual-obstacle maps and the final check; 0: one per core
  int max_postures_tried = 8;             // instantiations tried from other start postures after a posture refusal
  double max_slowdown = 3.0;              // a piece too fast for a joint is slowed down by at most this factor
  double slowdown_margin = 0.05;          // ... by the needed factor times (1 + margin)
  double link_detour_mm = 16.0;           // a link move that collides is led round via a point at most this far off
  double link_detour_clearance_mm = 1.0;  // ... keeping at least this distance between the parts that collided
  double sync_retract_mm = 6.0;      // a sync tasklet whose shaft meets its partner's is held back along its jaw axis
  std::string planning = "default";  // planning settings with the Cartesian tip speed limit
  std::map<std::string, ProgrammedSettings> programmed;  // by tasklet id
};

// Reads the "apply" keys of a task file (the file the task was loaded from: Task::source). Throws ConfigError
// naming file and key.
InstantiationSettings loadInstantiationSettings(const Task& task);
InstantiationSettings parseInstantiationSettings(const nlohmann::json& task_doc, const std::string& source);

// One instantiated tasklet in the output time base.
struct InstantiatedPrimitive {
  TaskletRef id;
  TaskletType type = TaskletType::kLinear;
  double t0 = 0.0, t1 = 0.0;
};

// The fluid grid of one instantiated 2d primitive (for the preview and tests).
struct FluidInstance {
  TaskletRef id;
  fluid::GridPlane plane;
  fluid::FlagGrid flags;
  std::vector<Eigen::Vector3d> learned;  // the learned path mapped into the new task frame (basis, mm)
  std::vector<Eigen::Vector3d> traced;   // the instantiated path (basis, mm)
  double stretch = 1.0;                  // duration factor (a longer detour keeps the learned speeds)
};

struct SkillResult {
  bool ok = false;
  std::string reason;  // refusal: track, tasklet, what failed
  io::Recording recording;
  std::vector<InstantiatedPrimitive> primitives;  // by track, then index
  std::vector<FluidInstance> fluids;
  Eigen::Isometry3d basis_T_task = Eigen::Isometry3d::Identity();
  double duration = 0.0;
  std::map<std::string, double> timing_ms;  // frame, vobs, fluid, schedule, sample, check, total
};

// The virtual-obstacle back end: samples of one problem (fluid::computeSamplesCpu or the OSMesa pass).
using VobsBackend = std::function<fluid::SampleMap(const fluid::VirtualObstacleProblem&)>;
// The CPU back end on a pool of `threads` workers kept across maps (0: one per core).
VobsBackend cpuVobsBackend(int threads = 0);
// threads, or one per core where threads is 0.
int workerThreads(int threads);

class Instantiator {
 public:
  // `knowledge`: KnowledgeBase::knowledge(task) (schema aramis.knowledge/1).
  // Without a back end: cpuVobsBackend(settings.threads). settings.threads 0 is resolved to one per core.
  Instantiator(const Task& task, InstantiationSettings settings, VobsBackend vobs = {});

  SkillResult apply(const nlohmann::json& knowledge, const model::Scene& scene) const;

  const Task& task() const { return task_; }
  const InstantiationSettings& settings() const { return settings_; }

 private:
  Task task_;
  InstantiationSettings settings_;
  VobsBackend vobs_;
};

// The period of the instantiated samples: the settings' cycle_s, else the shortest controller cycle of the task's
// tracks in the set-up (at most 7.1 ms).
double sampleCycle(const InstantiationSettings& s, const model::SetUp& setup, const Task& task);

// The `skill apply` stdout object (docs/cli.md "skill") of a result:
// {"ok":true,"duration":..,"primitives":[..],"timing_ms":{..}} or {"ok":false,"reason":".."}.
nlohmann::ordered_json resultJson(const SkillResult& result);

}  // namespace aramis::skill
