#include "aramis/control/simulated_setup.hpp"

#include <cstdlib>

#include <stdexcept>
#include <thread>

#include "aramis/hal/udp_force_sensor.hpp"
#include "child_process.hpp"

namespace aramis::control {

namespace {

std::filesystem::path makePrivateDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "aramis-simsetup-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw std::runtime_error("cannot make a directory for the amplifier socket");
  return pattern;
}

std::string joinInstruments(const std::vector<int>& v) {
  std::string out;
  for (int k : v) out += (out.empty() ? "" : ",") + std::to_string(k);
  return out;
}

}  // namespace

SimulatedSetUp::SimulatedSetUp(ControlUnit& unit, const LinkSettings& settings, const SimulatedSetUpOptions& options)
    : unit_(unit) {
  try {
    if (options.robots && settings.simulators.robots) {
      SimulatedRobotsOptions ro;
      ro.initial = options.initial;
      if (!settings.robots.empty()) {
        ro.reply_timeout = settings.robots.front().reply_timeout;
        ro.max_consecutive_lost = settings.robots.front().max_consecutive_lost;
      }
      robots_ = std::make_unique<SimulatedRobots>(unit, ro);
    }
    if (options.forces && settings.force.measure && settings.simulators.amplifier) startForces(settings, options);
  } catch (...) {
    endHelpers();
    throw;
  }
}

void SimulatedSetUp::startForces(const LinkSettings& settings, const SimulatedSetUpOptions& options) {
  const ForceLinkSettings& f = settings.force;
  hal::UdpForceSensorConfig sc;
  sc.bind_host = f.receive_host;
  sc.port = f.udp_port;
  sc.staleness_s = f.link.silence_s;
  auto sensor = std::make_unique<hal::UdpForceSensor>(sc);
  force_port_ = sensor->port();
  dir_ = makePrivateDir();
  const std::string socket = (dir_ / "amplifier.sock").string();
  const std::filesystem::path amp_log = options.log_dir.empty() ? "" : options.log_dir / "aramis-simamp.log";
  const std::filesystem::path fwd_log = options.log_dir.empty() ? "" : options.log_dir / "aramis-forced.log";
  instruments_ = settings.simulators.instruments;
  const std::string profile = options.force_profile.empty() ? settings.simulators.force_profile : options.force_profile;
  amplifier_ = std::make_unique<ChildProcess>(
      std::vector<std::string>{ChildProcess::locate("aramis-simamp", "ARAMIS_SIMAMP").string(), "--seqpacket", socket,
                               "--rate", std::to_string(f.rate_hz), "--instruments", joinInstruments(instruments_),
                               "--profile", profile},
      amp_log);
  amplifier_->waitForLine("seqpacket", std::chrono::milliseconds(5000));
  std::vector<std::string> fwd{ChildProcess::locate("aramis-forced", "ARAMIS_FORCED").string(),
                               "--can",
                               "seqpacket:" + socket,
                               "--udp",
                               f.receive_host + ":" + std::to_string(force_port_),
                               "--rate",
                               std::to_string(f.rate_hz)};
  if (!f.amplifiers.empty()) {
    fwd.emplace_back("--config");
    fwd.push_back(f.amplifiers.string());
  }
  forwarder_ = std::make_unique<ChildProcess>(fwd, fwd_log);
  unit_.attachForceSensor(std::move(sensor), f.link);
}

SimulatedSetUp::~SimulatedSetUp() {
  unit_.stop();
  servosOff();
  endHelpers();
}

void SimulatedSetUp::endHelpers() noexcept {
  try {
    if (forwarder_) forwarder_->stop();
    if (amplifier_) amplifier_->stop();
    robots_.reset();
  } catch (...) {
  }
  std::error_code ec;
  if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
}

void SimulatedSetUp::waitReady(std::chrono::milliseconds timeout) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  if (robots_) robots_->waitStreaming(timeout);
  if (!forwarder_) return;
  for (;;) {
    bool all = true;
    for (int k : instruments_) all = all && unit_.force(k).valid;
    if (all) return;
    if (std::chrono::steady_clock::now() > until)
      throw std::runtime_error("no forces from the simulated amplifier within " + std::to_string(timeout.count()) +
                               " ms (aramis-simamp -> aramis-forced -> UDP port " + std::to_string(force_port_) + ")");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void SimulatedSetUp::servosOff() {
  if (robots_) robots_->servosOff();
}

std::vector<pid_t> SimulatedSetUp::helperPids() const {
  std::vector<pid_t> out;
  for (const auto* p : {amplifier_.get(), forwarder_.get()})
    if (p && p->pid() > 0) out.push_back(p->pid());
  return out;
}

}  // namespace aramis::control
