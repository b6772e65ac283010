#pragma once
// Decomposition of a demonstration against a task (thesis 5.7.2). Instead of the
// thesis' greedy first-match scan, every tasklet chooses among all candidate events
// of its end type; each choice is checked by the tasklet's own plausibility tests
// (duration, straightness of linear and force primitives, planarity and loops of 2d
// primitives, the gripper state held) and against the cross-track relations, and a
// depth-first branch-and-bound search returns the cheapest consistent assignment.
// The greedy scan is kept as decomposeGreedy() for comparison (docs/skill.md).
#include <string>
#include <vector>

#include "aramis/skill/events.hpp"
#include "aramis/skill/task.hpp"

namespace aramis::skill {

struct PrimitiveSpan {
  TaskletRef id;
  TaskletType type = TaskletType::kLinear;
  double t0 = 0.0, t1 = 0.0;  // CSV time base; t0 = previous end (or aligned '=' start)
  double motion_t0 = 0.0;     // where the motion itself starts (after a pause or idle cluster)
  double t_leave = 0.0;       // end event left (clusters: when the tip moves on)
  EventType end = EventType::kNone;
  double cost = 0.0;
  std::string why;  // what was checked, with the figures
};

// What the search weighed for one tasklet (the learning panel's time line, reports).
struct CandidateTrace {
  double t1 = 0.0;  // candidate end, CSV time base
  EventType type = EventType::kNone;
  bool ok = false;     // passed the tasklet's own checks and the relations (at its first visit)
  double cost = 0.0;   // its cost where ok
  std::string detail;  // the figures, or what failed
};
struct TaskletTrace {
  TaskletRef id;
  std::vector<CandidateTrace> candidates;  // every distinct end weighed, by time
  bool chosen = false;                     // part of the accepted decomposition
  double chosen_t1 = 0.0;
};
struct SearchTrace {
  std::vector<TaskletTrace> tasklets;  // in search order
  // Rejection: the deepest tasklet the search reached, and the time it searched from.
  TaskletRef stopped_at;
  double stopped_from_t = 0.0;
};

struct Decomposition {
  bool accepted = false;
  std::string reason;                     // rejection: names track, tasklet and what failed
  std::vector<PrimitiveSpan> primitives;  // by track, then index
  std::size_t nodes = 0;                  // search nodes expanded
  SearchTrace trace;                      // what was weighed (decompose only)
};

struct SearchOptions {
  std::size_t max_nodes = 20000;
  double earliness_weight = 0.05;  // tie-break towards earlier events (the thesis' preference)
  double weakness_weight = 1.0;    // a cluster found only at the coarse radii (slow motion) costs this much more
};

Decomposition decompose(const Task& task, const Prepared& demo, const SearchOptions& options = {});

// The thesis' scan (5.7.2): per tasklet, the first event of the expected type after the
// previous end; rejected only when an event is missing or a 2d plane fit exceeds the threshold.
Decomposition decomposeGreedy(const Task& task, const Prepared& demo);

// Plausibility figures of one candidate primitive (exposed for tests and reports).
struct TaskletCheck {
  bool ok = false;
  double cost = 0.0;
  std::string detail;  // figures, or what failed
};
TaskletCheck checkTasklet(const Task& task, const TaskletDef& def, const Prepared& demo, double t0, double t1);

// Total-least-squares plane through points: centroid, unit normal, RMS distance.
struct PlaneFit {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double rms = 0.0;
};
PlaneFit fitPlane(const std::vector<Eigen::Vector3d>& points);

// Winding number of a path around a moving centre, measured in the plane of `normal`.
double windingNumber(const std::vector<Eigen::Vector3d>& path, const std::vector<Eigen::Vector3d>& centre,
                     const Eigen::Vector3d& normal);

}  // namespace aramis::skill
