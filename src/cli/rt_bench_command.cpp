// aramis-cli rt-bench (formats.md 3.10): runs the ControlUnit with the default
// simulated set-up (one aramis-simrobot process per track, free ports) and two
// PHANToM threads, and prints the loop periods of the robot and PHANToM threads.
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include "aramis/control/control_unit.hpp"
#include "aramis/control/simulated_setup.hpp"
#include "aramis/hal/mitsubishi_6sl.hpp"
#include "cli.hpp"

namespace aramis::cli {

namespace {

// Stand-in PHANToM for the benchmark: a stylus at rest (the simulated devices of the PHANToM branch replace it).
class RestingPhantom final : public hal::PhantomDevice {
 public:
  explicit RestingPhantom(std::string name) : name_(std::move(name)) {}
  std::string name() const override { return name_; }
  void open() override {}
  void close() noexcept override {}
  hal::StylusState servoFrame(const kin::Vector3& /*force_N*/) override {
    hal::StylusState s;
    s.frame = ++frame_;
    s.t_s = static_cast<double>(frame_) * 1e-3;
    return s;
  }
  double peakForceN() const override { return 8.5; }

 private:
  std::string name_;
  std::uint64_t frame_ = 0;
};

void printSummary(const char* key, const control::PeriodSummary& s) {
  std::printf("\"%s\":{\"p50\":%.3f,\"p99\":%.3f,\"max\":%.3f}", key, s.p50_ms, s.p99_ms, s.max_ms);
}

int runRtBench(const Args& args) {
  const double seconds = args.number("seconds", -1);
  if (!(seconds > 0 && seconds <= 3600)) throw UsageError("--seconds must be in (0, 3600]");
  const SetUp setup = SetUp::loadNamed(args.get("setup").value_or("default"));
  // Every address, port and rate from the set-up's link settings; the options override the link watchdogs.
  control::LinkSettings links = control::LinkSettings::load(setup);
  for (auto& r : links.robots) {
    if (args.get("max-lost")) r.max_consecutive_lost = maxLost(args);
    if (args.get("reply-timeout-ms")) r.reply_timeout = std::chrono::milliseconds(replyTimeoutMs(args));
  }
  control::ControlUnit unit(setup, links.unitOptions());
  std::unique_ptr<control::SimulatedSetUp> sims;
  try {
    sims = std::make_unique<control::SimulatedSetUp>(unit, links);
  } catch (const hal::LinkError& e) {
    std::fprintf(stderr, "aramis-cli: %s\n", e.what());
    return kExitLinkLost;
  }
  unit.attachPhantom(std::make_unique<RestingPhantom>("phantom-right"));
  unit.attachPhantom(std::make_unique<RestingPhantom>("phantom-left"));
  unit.useCollisionGate();
  unit.start();
  sims->waitReady();
  // A small motion of the last robot joint of every track, commanded at 100 Hz from this (non-real-time) thread.
  const std::int64_t t0 = control::monotonicNs();
  for (;;) {
    const double t = static_cast<double>(control::monotonicNs() - t0) * 1e-9;
    if (t >= seconds || unit.emergencyStopped()) break;
    for (const Track& tr : setup.tracks) {
      kin::Joints q = tr.home;
      q[5] += 0.02 * std::sin(2.0 * kin::kPi * 0.5 * t);
      unit.command(tr.id, q);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const bool estop = unit.emergencyStopped();
  unit.stop();
  sims->servosOff();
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
  return {"rt-bench",
          "loop periods of the ControlUnit's robot and PHANToM threads on the simulated set-up",
          "usage: aramis-cli rt-bench --seconds S [--setup default] [--max-lost 10] [--reply-timeout-ms 500]\n\n"
          "Starts the simulators the set-up's link settings name (one aramis-simrobot per track on free ports, the\n"
          "simulated amplifier and aramis-forced), connects a MELFA link to each robot, runs\n"
          "the ControlUnit (robot threads every 3 ms for the 7.11 ms controller, two PHANToM threads at 1 kHz,\n"
          "collision gate on) for S seconds with a small motion of every robot's last joint, and prints\n"
          "{\"robot_period_ms\":{\"p50\":..,\"p99\":..,\"max\":..},\"phantom_period_ms\":{...},\"sched\":\"fifo\"|"
          "\"other\"}.\n"
          "Exit 5 when a link failed or the central stop fired (then \"stopped\" names the reason).\n",
          {"seconds", "setup", "max-lost", "reply-timeout-ms"},
          {},
          runRtBench};
}

}  // namespace aramis::cli
