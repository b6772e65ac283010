#include "aramis/control/simulated_robots.hpp"

#include <stdexcept>
#include <string>
#include <thread>

#include "aramis/hal/mitsubishi_6sl.hpp"

namespace aramis::control {

namespace {

std::string degrees(const kin::Joints& q) {
  std::string out;
  for (int j = 0; j < kin::kRobotDof; ++j) out += (j ? "," : "") + std::to_string(kin::rad2deg(q[j]));
  return out;
}

}  // namespace

SimulatedRobots::SimulatedRobots(ControlUnit& unit, const SimulatedRobotsOptions& options) : unit_(unit) {
  const auto exe = sim::SimRobotProcess::locate();
  for (const Track& t : unit.setup().tracks) {
    const auto it = options.initial.find(t.id);
    const kin::Joints start = it == options.initial.end() ? t.home : it->second;
    processes_.push_back(
        std::make_unique<sim::SimRobotProcess>(exe, std::vector<std::string>{"--initial-deg", degrees(start)}));
    hal::Mitsubishi6SLConfig cfg;
    cfg.name = "track " + std::to_string(t.id) + " (" + t.name + ")";
    cfg.tcp_port = processes_.back()->tcpPort();
    cfg.udp_port = processes_.back()->udpPort();
    cfg.max_consecutive_lost = options.max_consecutive_lost;
    cfg.reply_timeout = cfg.realtime_timeout = options.reply_timeout;
    auto link = std::make_unique<hal::Mitsubishi6SL>(t.robot, cfg);
    link->connect();
    link->servosOn();
    unit.attachRobot(t.id, std::move(link));
  }
}

SimulatedRobots::~SimulatedRobots() = default;

void SimulatedRobots::waitStreaming(std::chrono::milliseconds timeout) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    bool all = true;
    for (int id : unit_.tracks()) all = all && unit_.robot(id).running;
    if (all) return;
    if (std::chrono::steady_clock::now() > until)
      throw sim::SimulatorUnavailable("the simulated robots did not start streaming within " +
                                      std::to_string(timeout.count()) + " ms");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void SimulatedRobots::servosOff() {
  for (const Track& t : unit_.setup().tracks) {
    try {
      unit_.link(t.id).servosOff();
    } catch (const hal::LinkError&) {
    }
  }
}

}  // namespace aramis::control
