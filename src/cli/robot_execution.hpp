#pragma once
// Execution of a checked plan on the robots for aramis-cli (keyframes --execute, skill apply --execute): the
// robots the set-up names (or every one simulated) through control::Launcher, the joint trajectory played
// through the ControlUnit, the outcome as the "executed" object of docs/cli.md.
#include <nlohmann/json.hpp>

#include "aramis/collision/collision_model.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/trajectory/plan_check.hpp"

namespace aramis::cli {

// "sim" or "setup" (UsageError otherwise, naming `option`).
bool simulatedExecution(const std::string& where, const std::string& option);

// Streams the checked plan in real time and reports {"cycles","final_error_deg","start_deg","final_deg"[,"stopped"]}
// (exit_code kExitLinkLost when a robot stopped). Throws control::LaunchError (exit 5) before anything moved
// when a robot cannot be connected or does not stand at the plan's first set-point.
// `rules`: the collision gate's (a skill's allowed contacts; default every pair).
nlohmann::ordered_json executeOnRobots(const model::SetUp& setup, const trajectory::PlanCheck& check, bool simulated,
                                       int& exit_code, const collision::CollisionRules& rules = {});

}  // namespace aramis::cli
