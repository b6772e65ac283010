// aramis-forced: force acquisition on the thesis' second computer (docs/protocols/force.md,
// docs/protocols/force.md). Reads strain-gauge amplifier frames and forwards
// calibrated forces over UDP to the control computer.
//   aramis-forced --can SOURCE --udp HOST:PORT [--rate HZ] [--config FILE] [--stall-ms MS]
// SIGUSR1 or a control datagram from HOST:PORT resets the offsets; SIGINT/SIGTERM end
// it, printing the counts as one JSON object on stdout. Exit: 0 ok, 2 bad arguments or
// configuration, 5 the source or the UDP destination cannot be opened.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "aramis/hal/force_forwarder.hpp"
#include "aramis/hal/robot.hpp"
#include "aramis/io/command_line.hpp"
#include "aramis/io/csv.hpp"
#include "aramis/model/config_error.hpp"

namespace {

std::atomic<bool> g_stop{false};
std::atomic<bool> g_reset{false};
static_assert(std::atomic<bool>::is_always_lock_free, "signal handlers need lock-free atomics");

void onStop(int /*signal*/) { g_stop.store(true, std::memory_order_release); }
void onReset(int /*signal*/) { g_reset.store(true, std::memory_order_release); }

constexpr const char* kUsage =
    "usage: aramis-forced --can SOURCE --udp HOST:PORT [--rate HZ] [--config FILE] [--stall-ms MS]\n"
    "  SOURCE      socketcan:IFACE (SocketCAN raw socket) or seqpacket:PATH (Unix SOCK_SEQPACKET socket\n"
    "              carrying one struct can_frame per packet)\n"
    "  HOST:PORT   where the force datagrams go (docs/protocols/force.md)\n"
    "  --rate HZ   nominal frame rate per instrument (default 1220); frames above 2 x HZ are dropped\n"
    "  --config    amplifier file, schema aramis.amplifiers/1 (default: instruments 1..3 at 0x610/0x620/0x630,\n"
    "              full scale 10 N, offset 0)\n"
    "  --stall-ms  report a stall after MS without a frame (default 100)\n"
    "SIGUSR1, or the control datagram of docs/protocols/force.md, resets the offsets; SIGINT/SIGTERM stop.\n";

[[noreturn]] void usage(const std::string& error) {
  std::cerr << "aramis-forced: " << error << "\n" << kUsage;
  std::exit(2);
}

// The options, or usage() on a bad command line.
aramis::io::CommandLine parse(int argc, char** argv) {
  try {
    aramis::io::CommandLine cl(aramis::io::CommandLine::arguments(argc, argv),
                               {"can", "udp", "rate", "config", "stall-ms"});
    if (cl.help()) {
      std::cout << kUsage;
      std::exit(0);
    }
    cl.noPositional();
    if (!cl.has("can")) usage("--can SOURCE is required");
    if (!cl.has("udp")) usage("--udp HOST:PORT is required");
    return cl;
  } catch (const aramis::io::UsageError& e) {
    usage(e.what());
  }
}

aramis::hal::ForwarderConfig forwarderConfig(const aramis::io::CommandLine& cl) {
  aramis::hal::ForwarderConfig config;
  const std::string udp = cl.require("udp");
  const auto colon = udp.rfind(':');
  double port = 0.0;
  if (colon == std::string::npos || colon == 0 || !aramis::io::parseFinite(udp.substr(colon + 1), port) ||
      !(port >= 1.0 && port <= 65535.0) || port != static_cast<double>(static_cast<int>(port)))
    usage("--udp expects HOST:PORT (port 1..65535), not '" + udp + "'");
  config.udp_host = udp.substr(0, colon);
  config.udp_port = static_cast<std::uint16_t>(port);
  try {
    config.rate_hz = cl.positive("rate", config.rate_hz);
    if (cl.has("stall-ms")) config.stall_timeout_s = cl.positive("stall-ms", 100.0) / 1000.0;
  } catch (const aramis::io::UsageError& e) {
    usage(e.what());
  }
  return config;
}

}  // namespace

int main(int argc, char** argv) {
  const aramis::io::CommandLine cl = parse(argc, argv);
  const aramis::hal::ForwarderConfig config = forwarderConfig(cl);

  aramis::hal::AmplifierConfig amplifiers = aramis::hal::AmplifierConfig::defaults();
  try {
    if (const auto file = cl.get("config")) amplifiers = aramis::hal::AmplifierConfig::load(*file);
  } catch (const aramis::model::ConfigError& e) {
    std::cerr << "aramis-forced: " << e.what() << "\n";
    return 2;
  }

  std::signal(SIGINT, onStop);
  std::signal(SIGTERM, onStop);
  std::signal(SIGUSR1, onReset);
  std::signal(SIGPIPE, SIG_IGN);
  try {
    aramis::hal::ForceForwarder forwarder(aramis::hal::openCanSource(cl.require("can")), std::move(amplifiers), config);
    forwarder.run(g_stop, g_reset);
    std::cout << forwarder.summaryJson() << std::endl;
  } catch (const std::invalid_argument& e) {
    usage(e.what());
  } catch (const aramis::hal::LinkError& e) {
    std::cerr << "aramis-forced: " << e.what() << "\n";
    return 5;
  }
  return 0;
}
