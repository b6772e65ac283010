#pragma once
// Evaluation of a learned skill at new places (thesis 6.2; `aramis-cli skill evaluate`, docs/skill.md
// "Evaluation"): the skill instantiated at N placements (placement.hpp), each result checked against every
// criterion of "What a correct instantiation shows" (docs/skill.md), its durations compared with the learned
// ones, and the sync mapping's held-out errors (affine against the recurrent network) reported.
//
// The criteria are computed here from the instantiated samples and the knowledge alone, not from what the
// instantiator reports about itself (its own check is the collision and reach check of step 8).
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aramis/model/scene.hpp"
#include "aramis/skill/instantiation.hpp"
#include "aramis/skill/placement.hpp"

namespace aramis::skill {

struct CriterionResult {
  int id = 0;           // 1 .. 7, the numbering of docs/skill.md
  std::string name;     // e.g. "winding"
  bool applies = true;  // 3-5 need the knot's tasklets, 7 a scene without obstacles
  bool passed = false;  // meaningful where applies
  double value = 0.0;   // the measured quantity (what `name` says; mm, counts or turns)
  double limit = 0.0;   // what it is held against
  std::string detail;   // where it failed
};

struct CriteriaLimits {
  double tip_speed_max_mm_s = 150.0;  // the planning settings' Cartesian limit
  double max_gap_s = 0.0071;          // the longest sample period allowed (the robot cycle)
};

// Every criterion on one successful instantiation in `scene`. `knowledge`: KnowledgeBase::knowledge(task).
std::vector<CriterionResult> checkCriteria(const SkillResult& result, const model::Scene& scene,
                                           const nlohmann::json& knowledge, const CriteriaLimits& limits);

// The discrete Frechet distance (Eiter and Mannila) of two polylines, each densified to `step` mm first.
double frechetDistance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, double step);
// The winding number of the points p round the moving axis through c with direction axis (in the plane
// normal to it), in turns.
double windingNumber(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& c,
                     const std::vector<Eigen::Vector3d>& axis);

struct TaskletDuration {
  std::string id;          // "1.3"
  double learned_s = 0.0;  // NaN where the knowledge has none (sync and programmed tasklets)
  double instantiated_s = 0.0;
};

struct PlacementOutcome {
  Placement placement;
  bool instantiated = false;  // false: refused, `reason` says why
  std::string reason;
  std::vector<CriterionResult> criteria;  // empty when refused
  bool success = false;                   // instantiated and every applying criterion passed
  double duration_s = 0.0;
  double apply_ms = 0.0;
  std::vector<TaskletDuration> tasklets;
};

struct SyncError {
  std::string id;  // the sync tasklet
  double affine_rms_mm = 0.0, network_rms_mm = 0.0;
  std::string used;  // which mapping apply uses ("affine")
};

struct Evaluation {
  std::vector<PlacementOutcome> outcomes;
  std::vector<SyncError> sync;
  double learned_duration_s = 0.0;  // the longest track's learned tasklets, summed
  int successes() const;
  int refusals() const;
};

// Instantiates at `count` placements drawn in order from `placements`.
Evaluation evaluateSkill(const Instantiator& instantiator, const nlohmann::json& knowledge, PlacementDrawer& placements,
                         int count, const CriteriaLimits& limits);

// The evaluation as JSON: {"placements", "successes", "refusals", "success_rate", "criteria": {"1": {"name",
// "applies", "passed"}, ...}, "durations", "sync", "outcomes": [...]}.
nlohmann::ordered_json evaluationJson(const Evaluation& e);

// The evaluation as one standalone SVG (thesis 6.2): left, per criterion the share of instantiated placements
// that passed it (bars, with the overall success rate first); right, per tasklet the instantiated durations
// (min to max, median marked) against the learned duration (a diamond).
std::string evaluationSvg(const Evaluation& e);

}  // namespace aramis::skill
