#include "robot_execution.hpp"

#include <algorithm>
#include <memory>

#include "aramis/control/launcher.hpp"
#include "aramis/control/trajectory_player.hpp"
#include "aramis/trajectory/trajectory_executor.hpp"
#include "cli.hpp"

namespace aramis::cli {

bool simulatedExecution(const std::string& where, const std::string& option) {
  if (where != "sim" && where != "setup")
    throw UsageError(option + " takes 'sim' (every robot simulated) or 'setup' (the robots the set-up file names)");
  return where == "sim";
}

// Streams a checked plan to the robots behind the ControlUnit (every one simulated, or what the set-up file
// names), in real time, and reports how closely the robots ended on the plan's last set-points. Throws
// control::LaunchError (exit 5) before anything moved when a robot cannot be connected or does not stand at the
// plan's first set-point.
nlohmann::ordered_json executeOnRobots(const model::SetUp& setup, const trajectory::PlanCheck& check, bool simulated,
                                       int& exit_code, const collision::CollisionRules& rules) {
  const auto trajectory = std::make_shared<const trajectory::JointTrajectory>(check);
  trajectory::Setpoints sp;
  trajectory->setpoint(0, sp);
  control::LinkSettings links = control::LinkSettings::load(setup);
  if (simulated) links.simulateAll();
  control::ControlUnit unit(setup, links.unitOptions());
  control::LaunchOptions options;
  options.forces = options.masters = options.pedals = options.instruments = false;
  for (const model::Track& t : setup.tracks)
    if (sp.active[static_cast<std::size_t>(t.id - 1)])
      options.initial[t.id] = sp.joints[static_cast<std::size_t>(t.id - 1)].robot;
  control::Launcher launcher(setup, links, options);
  launcher.launch(unit, rules);
  launcher.requireStartPosture(options.initial);
  // Set-points on the controller's clock (docs/control.md): each robot thread samples the trajectory itself.
  control::TrajectoryPlayer player(unit, trajectory);
  player.start();
  const control::PlaybackResult result = player.wait();
  double worst = 0.0;
  for (const control::TrackPlaybackError& e : result.final_error) worst = std::max(worst, e.error_deg);
  nlohmann::ordered_json start_deg, final_deg;
  for (const auto& [track, q] : options.initial) {
    const control::RobotSample r = unit.robot(track);
    nlohmann::json q0 = nlohmann::json::array(), q1 = nlohmann::json::array();
    for (int j = 0; j < kinematics::kRobotDof; ++j) {
      q0.push_back(kinematics::rad2deg(q[j]));
      q1.push_back(kinematics::rad2deg(r.measured[static_cast<std::size_t>(j)]));
    }
    start_deg[std::to_string(track)] = q0;
    final_deg[std::to_string(track)] = q1;
  }
  unit.stop();
  launcher.detach();
  launcher.servosOff();
  nlohmann::ordered_json e;
  e["cycles"] = result.completed ? trajectory->cycles() : result.cycles;
  e["final_error_deg"] = worst;
  e["start_deg"] = start_deg;  // where each robot had to stand (the plan's first set-point)
  e["final_deg"] = final_deg;  // the joints each robot measured at the end
  if (!result.stop_reason.empty()) {
    e["stopped"] = result.stop_reason;
    exit_code = kExitLinkLost;
  }
  return e;
}

}  // namespace aramis::cli
