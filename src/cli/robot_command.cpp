// aramis-cli robot (docs/cli.md "robot"): opens the data link of a robot controller,
// switches servos on, streams a small joint-space sine around the current posture
// in real-time mode, ends real-time mode and switches servos off.
#include <arpa/inet.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "aramis/control/loop_timing.hpp"
#include "aramis/hal/melfa/mitsubishi_6sl.hpp"
#include "cli.hpp"

namespace aramis::cli {

namespace {

constexpr double kAmplitudeRad = 3.0 * kinematics::kPi / 180.0;  // per joint
constexpr double kFrequencyHz = 0.5;

struct RunSummary {
  std::uint64_t cycles = 0, late = 0, lost = 0;
  double p99_ms = 0.0;
};

void print(const RunSummary& s, const std::string& error) {
  std::printf("{\"cycles\":%llu,\"late\":%llu,\"lost\":%llu,\"p99_period_ms\":%.3f",
              static_cast<unsigned long long>(s.cycles), static_cast<unsigned long long>(s.late),
              static_cast<unsigned long long>(s.lost), s.p99_ms);
  if (!error.empty()) {
    std::string e;
    for (const char c : error) {
      if (c == '"' || c == '\\') e += '\\';
      e += c;
    }
    std::printf(",\"error\":\"%s\"", e.c_str());
  }
  std::printf("}\n");
}

std::uint16_t portOption(const Args& args, const std::string& name) {
  const double v = args.number(name, -1);
  if (v < 1 || v > 65535 || v != std::floor(v)) throw UsageError("--" + name + " must be a port number 1..65535");
  return static_cast<std::uint16_t>(v);
}

// The controller's address: an IPv4 dotted quad or localhost (the R3 link speaks IPv4 only, docs/hal.md).
std::string hostOption(const Args& args) {
  const std::string host = args.require("host");
  in_addr a{};
  if (host != "localhost" && ::inet_pton(AF_INET, host.c_str(), &a) != 1)
    throw UsageError("--host '" + host + "' is not an IPv4 address (a dotted quad such as 192.168.0.20, or localhost)");
  return host;
}

}  // namespace

unsigned maxLost(const Args& args) {
  const double v = args.number("max-lost", 10);
  if (v < 1 || v > 100000 || v != std::floor(v)) throw UsageError("--max-lost must be an integer 1..100000");
  return static_cast<unsigned>(v);
}

long long replyTimeoutMs(const Args& args) {
  const double v = args.number("reply-timeout-ms", 500);
  if (v < 1 || v > 60000 || v != std::floor(v)) throw UsageError("--reply-timeout-ms must be an integer 1..60000");
  return static_cast<long long>(v);
}

namespace {

int runRobot(const Args& args) {
  const std::string model = args.get("model").value_or("melfa6sl");
  if (model != "melfa6sl") throw UsageError("--model: only melfa6sl has a link so far, not '" + model + "'");
  if (args.require("motion") != "sine") throw UsageError("--motion: only 'sine' is defined");
  const double seconds = args.number("seconds", -1);
  if (!(seconds > 0 && seconds <= 86400)) throw UsageError("--seconds must be in (0, 86400]");
  const double cycle_ms = args.numberIn("cycle-ms", 0.0, 0.1, 1000.0);
  hal::Mitsubishi6SLConfig cfg;
  cfg.name = model;
  cfg.host = hostOption(args);
  cfg.tcp_port = portOption(args, "tcp");
  cfg.udp_port = portOption(args, "udp");
  cfg.cycle_ms = cycle_ms;
  cfg.max_consecutive_lost = maxLost(args);
  cfg.reply_timeout = cfg.realtime_timeout = std::chrono::milliseconds(replyTimeoutMs(args));
  const model::RobotDescription desc = model::RobotDescription::loadNamed(model);
  hal::Mitsubishi6SL link(desc, cfg);
  control::PeriodHistogram periods;
  RunSummary sum;
  try {
    link.connect();
    link.servosOn();
    const kinematics::Joints q0 = link.readJoints();
    link.startRealTime();
    control::PeriodicTimer timer(control::robotThreadPeriod(link.controllerCycle()));
    const std::int64_t t0 = control::monotonicNs();
    std::int64_t last_send = 0;
    for (;;) {
      timer.wait();
      const double t = static_cast<double>(control::monotonicNs() - t0) * 1e-9;
      if (t >= seconds) break;
      kinematics::Joints q = q0;
      for (int j = 0; j < kinematics::kRobotDof; ++j) {
        const kinematics::JointLimits& lim = desc.chain.limits(j);
        q[j] = std::clamp(q0[j] + kAmplitudeRad * std::sin(2.0 * kinematics::kPi * kFrequencyHz * t), lim.min_rad,
                          lim.max_rad);
      }
      const hal::CycleResult r = link.tick(q);
      if (r.sent) {
        const std::int64_t now = control::monotonicNs();
        if (last_send != 0) periods.add(std::chrono::nanoseconds(now - last_send));
        last_send = now;
      }
    }
    link.stopRealTime();
    link.servosOff();
    link.disconnect();
  } catch (const hal::LinkError& e) {
    sum = {link.stats().sent, link.stats().late, link.stats().lost, periods.summary().p99_ms};
    print(sum, e.what());
    return kExitLinkLost;
  }
  sum = {link.stats().sent, link.stats().late, link.stats().lost, periods.summary().p99_ms};
  print(sum, {});
  return kExitOk;
}

}  // namespace

Command robotCommand() {
  return {"robot",
          "stream a joint-space sine to a robot controller in real-time mode",
          "usage: aramis-cli robot --model melfa6sl --host H --tcp PORT --udp PORT --motion sine --seconds S\n"
          "                        [--cycle-ms 7.11] [--max-lost 10] [--reply-timeout-ms 500]\n\n"
          "Opens the R3 data link (TCP), switches the servos on, streams a sine of 3 deg amplitude at 0.5 Hz on\n"
          "every joint around the current posture over MXT (UDP, one packet per controller cycle), then ends\n"
          "real-time mode and switches the servos off. Prints\n"
          "{\"cycles\":N,\"late\":L,\"lost\":M,\"p99_period_ms\":P}: command packets sent, sends more than 1.5\n"
          "controller cycles after the previous one, replies lost, and the p99 of the interval between command\n"
          "packets. A controller that stops answering ends it with exit 5 (servos off attempted; the summary\n"
          "then carries \"error\"). --max-lost: consecutive lost replies that count as a controller that stopped\n"
          "answering (default 10; a reply counts lost after 2 controller cycles, so 10 is about 142 ms at 7.11 ms).\n"
          "--reply-timeout-ms: the data link's reply timeout and the wait for the first MXT reply (default 500).\n",
          {"model", "host", "tcp", "udp", "motion", "seconds", "cycle-ms", "max-lost", "reply-timeout-ms"},
          {},
          runRobot};
}

}  // namespace aramis::cli
