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
#include <map>
#include <string>

#include "aramis/hal/force_forwarder.hpp"
#include "aramis/hal/robot.hpp"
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

double positiveNumber(const std::string& key, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !(v > 0.0)) usage(key + " expects a positive number, not '" + text + "'");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> opts;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (a != "--can" && a != "--udp" && a != "--rate" && a != "--config" && a != "--stall-ms")
      usage("unknown option '" + a + "'");
    if (i + 1 >= argc) usage(a + " needs a value");
    opts[a] = argv[++i];
  }
  if (!opts.count("--can")) usage("--can SOURCE is required");
  if (!opts.count("--udp")) usage("--udp HOST:PORT is required");

  aramis::hal::ForwarderConfig config;
  const std::string udp = opts["--udp"];
  const auto colon = udp.rfind(':');
  if (colon == std::string::npos || colon == 0) usage("--udp expects HOST:PORT, not '" + udp + "'");
  config.udp_host = udp.substr(0, colon);
  const double port = positiveNumber("--udp port", udp.substr(colon + 1));
  if (port > 65535 || port != static_cast<double>(static_cast<int>(port))) usage("--udp port out of range");
  config.udp_port = static_cast<std::uint16_t>(port);
  if (opts.count("--rate")) config.rate_hz = positiveNumber("--rate", opts["--rate"]);
  if (opts.count("--stall-ms")) config.stall_timeout_s = positiveNumber("--stall-ms", opts["--stall-ms"]) / 1000.0;

  aramis::hal::AmplifierConfig amplifiers = aramis::hal::AmplifierConfig::defaults();
  try {
    if (opts.count("--config")) amplifiers = aramis::hal::AmplifierConfig::load(opts["--config"]);
  } catch (const aramis::ConfigError& e) {
    std::cerr << "aramis-forced: " << e.what() << "\n";
    return 2;
  }

  std::signal(SIGINT, onStop);
  std::signal(SIGTERM, onStop);
  std::signal(SIGUSR1, onReset);
  std::signal(SIGPIPE, SIG_IGN);
  try {
    aramis::hal::ForceForwarder forwarder(aramis::hal::openCanSource(opts["--can"]), std::move(amplifiers), config);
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
