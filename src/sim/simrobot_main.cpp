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
#include <map>
#include <string>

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

double number(const std::map<std::string, std::string>& a, const std::string& key, double fallback) {
  const auto it = a.find(key);
  if (it == a.end()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0')
    throw std::invalid_argument("--" + key + ": not a number: " + it->second);
  return v;
}

std::uint16_t port(const std::map<std::string, std::string>& a, const std::string& key, double fallback) {
  const double v = number(a, key, fallback);
  if (v < 0 || v > 65535 || v != static_cast<double>(static_cast<int>(v)))
    throw std::invalid_argument("--" + key + " must be a port number 0..65535");
  return static_cast<std::uint16_t>(v);
}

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
    q[j] = v * aramis::kinematics::kPi / 180.0;
    at = comma + 1;
  }
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> args;
  const std::string known[] = {
      "model",        "bind",     "tcp",           "udp",         "cycle-ms",    "servo-on-delay-ms",
      "drop-pct",     "delay-ms", "duplicate-pct", "reorder-pct", "garbage-pct", "foreign-pct",
      "silent-after", "seed",     "initial-deg"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      return 0;
    }
    bool ok = a.rfind("--", 0) == 0 && i + 1 < argc;
    if (ok) {
      ok = false;
      for (const auto& k : known) ok = ok || a.substr(2) == k;
    }
    if (!ok) {
      std::cerr << "aramis-simrobot: unknown option or missing value: " << a << "\n" << kUsage;
      return 2;
    }
    args[a.substr(2)] = argv[++i];
  }
  try {
    const std::string model = args.count("model") ? args["model"] : "melfa6sl";
    if (model != "melfa6sl") throw std::invalid_argument("--model: only melfa6sl is simulated, not '" + model + "'");
    aramis::sim::SimRobotOptions opt;
    opt.bind = args.count("bind") ? args["bind"] : "127.0.0.1";
    opt.tcp_port = port(args, "tcp", 10001);
    opt.udp_port = port(args, "udp", 10000);
    opt.cycle_ms = number(args, "cycle-ms", 0.0);
    if (opt.cycle_ms < 0 || opt.cycle_ms > 1000) throw std::invalid_argument("--cycle-ms must be in (0, 1000]");
    opt.servo_on_delay_ms = number(args, "servo-on-delay-ms", 50.0);
    auto& f = opt.faults;
    f.drop_pct = number(args, "drop-pct", 0);
    f.delay_ms = number(args, "delay-ms", 0);
    f.duplicate_pct = number(args, "duplicate-pct", 0);
    f.reorder_pct = number(args, "reorder-pct", 0);
    f.garbage_pct = number(args, "garbage-pct", 0);
    f.foreign_pct = number(args, "foreign-pct", 0);
    f.silent_after_s = number(args, "silent-after", -1);
    f.seed = static_cast<std::uint64_t>(number(args, "seed", 1));
    if (args.count("initial-deg")) opt.initial = jointsDeg(args["initial-deg"]);
    if (args.count("parent-pid")) {
      const auto parent = static_cast<pid_t>(number(args, "parent-pid", 0));
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) return 0;  // the parent is already gone
    }
    aramis::sim::SimRobot sim(aramis::RobotDescription::loadNamed(model), opt);
    std::signal(SIGTERM, onSignal);
    std::signal(SIGINT, onSignal);
    std::printf("{\"tcp\":%u,\"udp\":%u}\n", sim.tcpPort(), sim.udpPort());
    std::fflush(stdout);
    sim.run(g_stop);
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "aramis-simrobot: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "aramis-simrobot: error: " << e.what() << "\n";
    return 1;
  }
}
