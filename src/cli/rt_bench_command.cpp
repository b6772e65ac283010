// aramis-cli rt-bench (docs/cli.md): runs the ControlUnit on the devices the set-up file names (the default
// set-up: one aramis-simrobot process per track on free ports, the simulated force chain and the two simulated
// PHANToMs of links.phantoms), through the Launcher, and prints the loop periods of the robot and PHANToM threads.
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include "aramis/control/control_unit.hpp"
#include "aramis/control/launcher.hpp"
#include "cli.hpp"

namespace aramis::cli {

namespace {

void printSummary(const char* key, const control::PeriodSummary& s) {
  std::printf("\"%s\":{\"p50\":%.3f,\"p99\":%.3f,\"max\":%.3f}", key, s.p50_ms, s.p99_ms, s.max_ms);
}

int runRtBench(const Args& args) {
  const double seconds = args.number("seconds", -1);
  if (!(seconds > 0 && seconds <= 3600)) throw UsageError("--seconds must be in (0, 3600]");
  const model::SetUp setup = model::SetUp::loadNamed(args.get("setup").value_or("default"));
  // Every address, port and rate from the set-up's link settings; the options override the link watchdogs.
  control::LinkSettings links = control::LinkSettings::load(setup);
  for (auto& r : links.robots) {
    if (args.get("max-lost")) r.max_consecutive_lost = maxLost(args);
    if (args.get("reply-timeout-ms")) r.reply_timeout = std::chrono::milliseconds(replyTimeoutMs(args));
  }
  const std::string robots = args.get("robots").value_or("setup");
  if (robots != "setup" && robots != "sim") throw UsageError("--robots must be setup or sim");
  if (robots == "sim") links.simulateAll();
  control::ControlUnit unit(setup, links.unitOptions());
  control::LaunchOptions lo;
  lo.pedals = false;
  control::Launcher launcher(setup, links, lo);
  try {
    launcher.launch(unit);
  } catch (const control::LaunchError& e) {
    std::fprintf(stderr, "aramis-cli: %s\n", e.what());
    return kExitLinkLost;
  }
  // A small motion of the last robot joint of every track, commanded at 100 Hz from this (non-real-time) thread.
  const std::int64_t t0 = control::monotonicNs();
  for (;;) {
    const double t = static_cast<double>(control::monotonicNs() - t0) * 1e-9;
    if (t >= seconds || unit.emergencyStopped()) break;
    for (const model::Track& tr : setup.tracks) {
      kinematics::Joints q = tr.home;
      q[5] += 0.02 * std::sin(2.0 * kinematics::kPi * 0.5 * t);
      unit.command(tr.id, q);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const bool estop = unit.emergencyStopped();
  unit.stop();
  launcher.detach();
  launcher.servosOff();
  std::printf("{");
  printSummary("robot_period_ms", unit.robotPeriodsAll());
  std::printf(",");
  printSummary("phantom_period_ms", unit.phantomPeriodsAll());
  std::printf(",\"sched\":\"%s\"", unit.sched().c_str());
  if (estop) std::printf(",\"stopped\":\"%s\"", unit.stopReason().c_str());
  std::printf("}\n");
  return estop ? kExitLinkLost : kExitOk;
}

}  // namespace

Command rtBenchCommand() {
  return {
      "rt-bench",
      "loop periods of the ControlUnit's robot and PHANToM threads on the simulated set-up",
      "usage: aramis-cli rt-bench --seconds S [--setup default] [--robots setup|sim] [--max-lost 10]\n"
      "                          [--reply-timeout-ms 500]\n\n"
      "Connects the devices the set-up file's links name (--robots sim: every one simulated; the default set-up\n"
      "simulates them all: one aramis-simrobot per track on free ports, the simulated amplifier and\n"
      "aramis-forced, the simulated PHANToMs of links.phantoms), runs\n"
      "the ControlUnit (robot threads every 3 ms for the 7.11 ms controller, a PHANToM thread per master at 1 kHz,\n"
      "collision gate on) for S seconds with a small motion of every robot's last joint, and prints\n"
      "{\"robot_period_ms\":{\"p50\":..,\"p99\":..,\"max\":..},\"phantom_period_ms\":{...},\"sched\":\"fifo\"|"
      "\"other\"}.\n"
      "Exit 5 when a device cannot be connected (naming it and its set-up key) or the central stop fired (then\n"
      "\"stopped\" names the reason).\n",
      {"seconds", "setup", "robots", "max-lost", "reply-timeout-ms"},
      {},
      runRtBench};
}

}  // namespace aramis::cli
