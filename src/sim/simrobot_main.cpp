// aramis-simrobot: a simulated robot controller as a separate process (docs/hal.md "The simulator").
//   aramis-simrobot --model melfa6sl --bind 127.0.0.1 --tcp PORT --udp PORT [--cycle-ms 7.11] [faults]
// Port 0 picks a free port; the chosen ports are printed on stdout as one JSON line
// {"tcp":P,"udp":Q} once the sockets are bound. SIGTERM or SIGINT ends it.
#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>

#include "aramis/io/command_line.hpp"
#include "aramis/kinematics/frame.hpp"
#include "aramis/sim/sim_robot.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void onSignal(int /*sig*/) { g_stop.store(true); }

const char* kUsage =
    "usage: aramis-simrobot --model melfa6sl [--bind 127.0.0.1] [--tcp 10001] [--udp 10000] [--cycle-ms MS]\n"
    "       [--servo-on-delay-ms 50] [--drop-pct P] [--delay-ms MS] [--duplicate-pct P] [--reorder-pct P]\n"
    "       [--garbage-pct P] [--foreign-pct P] [--silent-after S] [--seed N] [--initial-deg J1,..,J6]\n"
    "       [--parent-pid PID]   (ends with that process: SIGTERM when it dies)\n\n"
    "A simulated MELFA controller: R3 data link on TCP, MXT real-time packets on UDP\n"
    "(docs/protocols/melfa.md). Port 0 picks a free port; the ports are printed as {\"tcp\":P,\"udp\":Q}.\n"
    "Fault injection (tests): drop, delay, duplicate, reorder or garble replies, send copies from a\n"
    "foreign port, or fall silent S seconds after the first UDP packet.\n";

aramis::kinematics::Joints jointsDeg(const std::string& text) {
  aramis::kinematics::Joints q;
  std::size_t at = 0;
  for (int j = 0; j < aramis::kinematics::kRobotDof; ++j) {
    const std::size_t comma = text.find(',', at);
    const std::string field = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    if (field.empty() || *end != '\0' || (j < aramis::kinematics::kRobotDof - 1 && comma == std::string::npos))
      throw std::invalid_argument("--initial-deg needs six comma-separated numbers (deg), not '" + text + "'");
    q[j] = aramis::kinematics::deg2rad(v);
    at = comma + 1;
  }
  return q;
}

// The simulator's options from the command line; throws io::UsageError (bad option) or std::invalid_argument.
aramis::sim::SimRobotOptions simOptions(const aramis::io::CommandLine& cl) {
  aramis::sim::SimRobotOptions opt;
  opt.bind = cl.value("bind", "127.0.0.1");
  opt.tcp_port = static_cast<std::uint16_t>(cl.integer("tcp", 10001, 0, 65535));
  opt.udp_port = static_cast<std::uint16_t>(cl.integer("udp", 10000, 0, 65535));
  opt.cycle_ms = cl.numberIn("cycle-ms", 0.0, 0.0, 1000.0);
  opt.servo_on_delay_ms = cl.number("servo-on-delay-ms", 50.0);
  auto& f = opt.faults;
  f.drop_pct = cl.number("drop-pct", 0);
  f.delay_ms = cl.number("delay-ms", 0);
  f.duplicate_pct = cl.number("duplicate-pct", 0);
  f.reorder_pct = cl.number("reorder-pct", 0);
  f.garbage_pct = cl.number("garbage-pct", 0);
  f.foreign_pct = cl.number("foreign-pct", 0);
  f.silent_after_s = cl.number("silent-after", -1);
  f.seed = static_cast<std::uint64_t>(cl.number("seed", 1));
  if (const auto deg = cl.get("initial-deg")) opt.initial = jointsDeg(*deg);
  return opt;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const aramis::io::CommandLine cl(
        aramis::io::CommandLine::arguments(argc, argv),
        {"model", "bind", "tcp", "udp", "cycle-ms", "servo-on-delay-ms", "drop-pct", "delay-ms", "duplicate-pct",
         "reorder-pct", "garbage-pct", "foreign-pct", "silent-after", "seed", "initial-deg", "parent-pid"});
    if (cl.help()) {
      std::printf("%s", kUsage);
      return 0;
    }
    cl.noPositional();
    const std::string model = cl.value("model", "melfa6sl");
    if (model != "melfa6sl") throw std::invalid_argument("--model: only melfa6sl is simulated, not '" + model + "'");
    const aramis::sim::SimRobotOptions opt = simOptions(cl);
    if (cl.has("parent-pid")) {
      const auto parent = static_cast<pid_t>(cl.integer("parent-pid", 0, 1, std::numeric_limits<pid_t>::max()));
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) return 0;  // the parent is already gone
    }
    aramis::sim::SimRobot sim(aramis::model::RobotDescription::loadNamed(model), opt);
    std::signal(SIGTERM, onSignal);
    std::signal(SIGINT, onSignal);
    std::printf("{\"tcp\":%u,\"udp\":%u}\n", sim.tcpPort(), sim.udpPort());
    std::fflush(stdout);
    sim.run(g_stop);
    return 0;
  } catch (const aramis::io::UsageError& e) {
    std::cerr << "aramis-simrobot: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "aramis-simrobot: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "aramis-simrobot: error: " << e.what() << "\n";
    return 1;
  }
}
