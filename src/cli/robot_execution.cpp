#include "robot_execution.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "aramis/control/launcher.hpp"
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
nlohmann::ordered_json executeOnRobots(const SetUp& setup, const traj::PlanCheck& check, bool simulated, int& exit_code,
                                       const collision::CollisionRules& rules) {
  const traj::JointTrajectory trajectory(check);
  traj::Setpoints sp;
  trajectory.setpoint(0, sp);
  control::LinkSettings links = control::LinkSettings::load(setup);
  if (simulated) links.simulateAll();
  control::ControlUnit unit(setup, links.unitOptions());
  control::LaunchOptions options;
  options.forces = options.masters = options.pedals = options.instruments = false;
  for (const Track& t : setup.tracks)
    if (sp.active[static_cast<std::size_t>(t.id - 1)])
      options.initial[t.id] = sp.joints[static_cast<std::size_t>(t.id - 1)].robot;
  control::Launcher launcher(setup, links, options);
  launcher.launch(unit, rules);
  launcher.requireStartPosture(options.initial);
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < trajectory.cycles() && !unit.emergencyStopped(); ++k) {
    std::this_thread::sleep_until(start +
                                  std::chrono::duration<double>(static_cast<double>(k) * trajectory.cycleSeconds()));
    trajectory.setpoint(k, sp);
    for (const Track& t : setup.tracks)
      if (sp.active[static_cast<std::size_t>(t.id - 1)])
        unit.command(t.id, sp.joints[static_cast<std::size_t>(t.id - 1)].robot);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // let the controllers settle on the last set-point
  double worst = 0.0;
  nlohmann::ordered_json start_deg, final_deg;
  for (const Track& t : setup.tracks) {
    if (!sp.active[static_cast<std::size_t>(t.id - 1)]) continue;
    const control::RobotSample r = unit.robot(t.id);
    nlohmann::json q0 = nlohmann::json::array(), q1 = nlohmann::json::array();
    for (int j = 0; j < kin::kRobotDof; ++j) {
      worst = std::max(worst, std::abs(r.measured[static_cast<std::size_t>(j)] -
                                       sp.joints[static_cast<std::size_t>(t.id - 1)].robot[j]));
      q0.push_back(kin::rad2deg(options.initial.at(t.id)[j]));
      q1.push_back(kin::rad2deg(r.measured[static_cast<std::size_t>(j)]));
    }
    start_deg[std::to_string(t.id)] = q0;
    final_deg[std::to_string(t.id)] = q1;
  }
  const bool stopped = unit.emergencyStopped();
  const std::string reason = stopped ? unit.stopReason() : "";
  unit.stop();
  launcher.detach();
  launcher.servosOff();
  nlohmann::ordered_json e;
  e["cycles"] = trajectory.cycles();
  e["final_error_deg"] = kin::rad2deg(worst);
  e["start_deg"] = start_deg;  // where each robot had to stand (the plan's first set-point)
  e["final_deg"] = final_deg;  // the joints each robot measured at the end
  if (stopped) {
    e["stopped"] = reason;
    exit_code = kExitLinkLost;
  }
  return e;
}

}  // namespace aramis::cli
