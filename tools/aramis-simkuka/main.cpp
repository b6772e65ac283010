// aramis-simkuka: the simulated server on a Kuka KR6 controller (thesis 3.1.1,
// docs/protocols/kuka.md) on a pseudo-terminal.
//   aramis-simkuka --pty [--cycle-ms 20] [--model kr6] [--seconds S]
// Creates a pseudo-terminal with posix_openpt, prints {"pty":"/dev/pts/N",...} as one
// JSON line on stdout and serves the KukaKR6 link there until SIGINT/SIGTERM (or S s).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include "aramis/io/command_line.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/sim/kuka_server.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onStop(int /*signal*/) { g_stop.store(true); }

constexpr const char* kUsage = "usage: aramis-simkuka --pty [--cycle-ms 20] [--model kr6] [--seconds S]\n";

[[noreturn]] void usage(const std::string& error) {
  std::cerr << "aramis-simkuka: " << error << "\n" << kUsage;
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  double cycle_ms = 20.0, seconds = 0.0;
  std::string model = "kr6";
  try {
    const aramis::io::CommandLine cl(aramis::io::CommandLine::arguments(argc, argv), {"cycle-ms", "seconds", "model"},
                                     {"pty"});
    if (cl.help()) {
      std::cout << kUsage;
      return 0;
    }
    cl.noPositional();
    if (!cl.flag("pty")) usage("--pty is required (the only transport so far)");
    cycle_ms = cl.positive("cycle-ms", cycle_ms);
    seconds = cl.positive("seconds", seconds);
    model = cl.value("model", model);
  } catch (const aramis::io::UsageError& e) {
    usage(e.what());
  }
  std::signal(SIGINT, onStop);
  std::signal(SIGTERM, onStop);
  try {
    auto robot = aramis::model::RobotDescription::loadNamed(model);
    auto terminal = aramis::sim::PseudoTerminal::open();
    const std::string path = terminal.slave_path;
    aramis::sim::KukaServer server(std::move(robot), std::move(terminal.master),
                                   std::chrono::microseconds(static_cast<long>(cycle_ms * 1000)));
    server.start();
    std::cout << "{\"pty\":\"" << path << "\",\"cycle_ms\":" << cycle_ms << ",\"model\":\"" << model << "\"}"
              << std::endl;
    const auto start = std::chrono::steady_clock::now();
    while (!g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (seconds > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(seconds)) break;
    }
    server.stop();
    const auto c = server.counts();
    std::cout << "{\"cycles\":" << c.cycles << ",\"drops\":" << c.drops << ",\"bad_frames\":" << c.bad_frames << "}"
              << std::endl;
  } catch (const aramis::model::ConfigError& e) {
    std::cerr << "aramis-simkuka: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "aramis-simkuka: " << e.what() << "\n";
    return 5;
  }
  return 0;
}
