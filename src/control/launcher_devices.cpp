// Masters, forces and pedals of the Launcher (include/aramis/control/launcher.hpp).
#include <net/if.h>

#include <cstdlib>
#include <thread>

#include "aramis/hal/evdev_pedals.hpp"
#include "aramis/hal/phantom_factory.hpp"
#include "aramis/hal/simulated_pedals.hpp"
#include "aramis/hal/udp_force_sensor.hpp"
#include "launcher_devices.hpp"

namespace aramis::control {

namespace {

class BorrowedPhantom final : public hal::PhantomDevice {
 public:
  explicit BorrowedPhantom(hal::PhantomDevice& device) : device_(device) {}
  std::string name() const override { return device_.name(); }
  void open() override {}            // opened by the launcher
  void close() noexcept override {}  // closed by the launcher
  hal::StylusState servoFrame(const kinematics::Vector3& force_N) override { return device_.servoFrame(force_N); }
  double peakForceN() const override { return device_.peakForceN(); }

 private:
  hal::PhantomDevice& device_;
};

class BorrowedForceSensor final : public hal::ForceSensor {
 public:
  explicit BorrowedForceSensor(hal::ForceSensor& sensor) : sensor_(sensor) {}
  std::optional<hal::ForceReading> latest(int instrument) override { return sensor_.latest(instrument); }
  void resetOffsets() override { sensor_.resetOffsets(); }
  int poll() override { return sensor_.poll(); }

 private:
  hal::ForceSensor& sensor_;
};

class MasterDevice final : public Launcher::Device {
 public:
  MasterDevice(const PhantomLinkSettings& p, bool hand) : p_(p) {
    if (hand) hand_ = std::make_shared<hal::HandStylus>();
    kind = DeviceKind::Master;
    name = p.device.stem().string();
    key = p.key;
    simulated = p.simulated;
  }
  ~MasterDevice() override { disconnect(); }
  void connect() override {
    if (device_) return;
    try {
      hal::MadePhantomDevice made = hal::makePhantomDevice(p_.device, {p_.simulated, hand_});
      name = made.device->name();
      made.device->open();
      device_ = std::move(made.device);
      following_ = made.hand != nullptr;
    } catch (const std::exception& e) {
      throw LaunchError(name, key + ".device", e.what());
    }
  }
  void disconnect() noexcept override {
    if (device_) device_->close();
    device_.reset();
  }
  bool connected() const override { return device_ != nullptr; }
  void attach(ControlUnit& unit) override {
    if (device_) unit.attachPhantom(std::make_unique<BorrowedPhantom>(*device_));
  }
  DeviceState state(const ControlUnit* unit) const override {
    if (!device_) return fault.empty() ? DeviceState::Disconnected : DeviceState::Fault;
    return unit != nullptr ? DeviceState::RealTime : DeviceState::Connected;
  }
  std::string where() const override {
    return (simulated ? "simulated, " : "") + std::string(hand() ? "by hand, " : "") + p_.device.string();
  }
  std::shared_ptr<hal::HandStylus> hand() const { return device_ && following_ ? hand_ : nullptr; }

 private:
  PhantomLinkSettings p_;
  std::unique_ptr<hal::PhantomDevice> device_;
  std::shared_ptr<hal::HandStylus> hand_;  // with LaunchOptions::hand_masters, kept across reconnects
  bool following_ = false;                 // device_ follows hand_
};

std::string joinInstruments(const std::vector<int>& v) {
  std::string out;
  for (int k : v) out += (out.empty() ? "" : ",") + std::to_string(k);
  return out;
}

// The force chain. Simulated: aramis-simamp -> private seqpacket socket -> aramis-forced -> UDP. Local:
// aramis-forced started here on links.force.can. Remote: only the UDP receiver (the forwarder runs on the
// second computer). Connected means datagrams arrive.
class ForceDevice final : public Launcher::Device {
 public:
  explicit ForceDevice(const DeviceContext& c) : f_(c.settings.force), c_(c) {
    kind = DeviceKind::Forces;
    name = "forces";
    key = "links.force";
    simulated = c.settings.simulators.amplifier;
  }
  ~ForceDevice() override { disconnect(); }

  void connect() override {
    if (sensor_) return;
    try {
      bind();
      if (simulated) startSimulatedChain();
      if (!simulated && f_.forwarder == "local") startLocalForwarder();
      awaitData();
    } catch (const LaunchError&) {
      disconnect();
      throw;
    } catch (const std::exception& e) {
      disconnect();
      throw LaunchError(name, key, e.what());
    }
  }

  void disconnect() noexcept override {
    try {
      if (forwarder_) forwarder_->stop();
      if (amplifier_) amplifier_->stop();
    } catch (...) {
    }
    forwarder_.reset();
    amplifier_.reset();
    sensor_.reset();
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
    dir_.clear();
  }

  bool connected() const override { return sensor_ != nullptr; }
  void attach(ControlUnit& unit) override {
    if (sensor_) unit.attachForceSensor(std::make_unique<BorrowedForceSensor>(*sensor_), f_.link);
  }
  DeviceState state(const ControlUnit* unit) const override {
    if (!sensor_) return fault.empty() ? DeviceState::Disconnected : DeviceState::Fault;
    if (unit == nullptr) return DeviceState::Connected;
    return unit->forceLinkSilent() ? DeviceState::Fault : DeviceState::RealTime;
  }
  std::string where() const override {
    if (simulated) return "simulated (aramis-simamp, aramis-forced) -> UDP " + std::to_string(port_);
    return (f_.forwarder == "local" ? "aramis-forced here on " + f_.can : "forwarder on the second computer") + " -> " +
           f_.receive_host + ":" + std::to_string(port_);
  }
  std::vector<pid_t> pids() const override {
    std::vector<pid_t> out;
    for (const auto* p : {amplifier_.get(), forwarder_.get()})
      if (p && p->pid() > 0) out.push_back(p->pid());
    return out;
  }
  std::uint16_t port() const { return port_; }

 private:
  void bind() {
    hal::UdpForceSensorConfig sc;
    sc.bind_host = f_.receive_host;
    sc.port = f_.udp_port;
    sc.staleness_s = f_.link.silence_s;
    try {
      sensor_ = std::make_unique<hal::UdpForceSensor>(sc);
    } catch (const std::exception& e) {
      throw LaunchError(name, key + ".udp_port", e.what());
    }
    port_ = sensor_->port();
  }

  std::filesystem::path logFile(const std::string& program) const {
    return c_.options.log_dir.empty() ? std::filesystem::path() : c_.options.log_dir / (program + ".log");
  }

  void startForwarder(const std::string& can) {
    std::vector<std::string> args{
        "--can", can, "--udp", f_.receive_host + ":" + std::to_string(port_), "--rate", std::to_string(f_.rate_hz)};
    if (!f_.amplifiers.empty()) {
      args.emplace_back("--config");
      args.push_back(f_.amplifiers.string());
    }
    forwarder_ = startHelper("aramis-forced", "ARAMIS_FORCED", args, logFile("aramis-forced"));
  }

  void startSimulatedChain() {
    std::string pattern = (std::filesystem::temp_directory_path() / "aramis-launch-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw LaunchError(name, key, "cannot make a directory for a socket");
    dir_ = pattern;
    const std::string socket = (dir_ / "amplifier.sock").string();
    const std::string profile =
        c_.options.force_profile.empty() ? c_.settings.simulators.force_profile : c_.options.force_profile;
    amplifier_ = startHelper("aramis-simamp", "ARAMIS_SIMAMP",
                             {"--seqpacket", socket, "--rate", std::to_string(f_.rate_hz), "--instruments",
                              joinInstruments(c_.settings.simulators.instruments), "--profile", profile},
                             logFile("aramis-simamp"));
    amplifier_->waitForLine("seqpacket", std::chrono::milliseconds(5000));
    startForwarder("seqpacket:" + socket);
  }

  // The CAN source must exist on this computer before aramis-forced is started on it.
  void startLocalForwarder() {
    const std::string can = f_.can;
    if (can.rfind("socketcan:", 0) == 0) {
      const std::string iface = can.substr(10);
      if (::if_nametoindex(iface.c_str()) == 0)
        throw LaunchError(name, key + ".can", "no CAN interface '" + iface + "' on this computer");
    } else if (!std::filesystem::exists(can.substr(10))) {
      throw LaunchError(name, key + ".can", "no socket " + can.substr(10));
    }
    startForwarder(can);
  }

  void awaitData() {
    const auto wait =
        simulated ? std::max(c_.options.force_wait, std::chrono::milliseconds(5000)) : c_.options.force_wait;
    const auto until = std::chrono::steady_clock::now() + wait;
    for (;;) {
      sensor_->poll();
      for (int k = 1; k <= hal::UdpForceSensor::kMaxInstrument; ++k)
        if (sensor_->latest(k)) return;
      if (std::chrono::steady_clock::now() > until)
        throw LaunchError(name, key + ".udp_port",
                          "no force datagrams arrived on " + f_.receive_host + ":" + std::to_string(port_) +
                              " within " + std::to_string(wait.count()) + " ms (" + where() + ")");
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  ForceLinkSettings f_;
  DeviceContext c_;
  std::unique_ptr<hal::UdpForceSensor> sensor_;
  std::unique_ptr<hal::ChildProcess> amplifier_, forwarder_;
  std::filesystem::path dir_;
  std::uint16_t port_ = 0;
};

class PedalDevice final : public Launcher::Device {
 public:
  explicit PedalDevice(const PedalLinkSettings& p) : p_(p) {
    kind = DeviceKind::Pedals;
    name = "pedals";
    key = "links.pedals";
    simulated = p.simulated;
  }
  void connect() override {
    if (pedals_) return;
    std::vector<std::string> names;
    for (const auto& k : p_.keys) names.push_back(k.first);
    if (simulated) {
      pedals_ = std::make_unique<hal::MemoryFootPedals>(names);
      return;
    }
    try {
      pedals_ = std::make_unique<hal::EvdevPedals>(p_.device, p_.keys);
    } catch (const std::exception& e) {
      throw LaunchError(name, key + ".device", e.what());
    }
  }
  void disconnect() noexcept override { pedals_.reset(); }
  bool connected() const override { return pedals_ != nullptr; }
  void attach(ControlUnit& /*unit*/) override {}
  DeviceState state(const ControlUnit* /*unit*/) const override {
    if (!pedals_) return fault.empty() ? DeviceState::Disconnected : DeviceState::Fault;
    if (const auto* e = dynamic_cast<const hal::EvdevPedals*>(pedals_.get()); e && e->ended())
      return DeviceState::Fault;
    return DeviceState::Connected;
  }
  std::string where() const override { return simulated ? "simulated (on screen, keys)" : p_.device; }
  hal::FootPedals* pedals() const { return pedals_.get(); }

 private:
  PedalLinkSettings p_;
  std::unique_ptr<hal::FootPedals> pedals_;
};

}  // namespace

std::unique_ptr<Launcher::Device> makeMasterDevice(const DeviceContext& c, const PhantomLinkSettings& p) {
  return std::make_unique<MasterDevice>(p, c.options.hand_masters);
}
std::unique_ptr<Launcher::Device> makeForceDevice(const DeviceContext& c) { return std::make_unique<ForceDevice>(c); }
std::unique_ptr<Launcher::Device> makePedalDevice(const DeviceContext& c) {
  return std::make_unique<PedalDevice>(c.settings.pedals);
}

hal::FootPedals* pedalsOf(const Launcher::Device& d) {
  const auto* p = dynamic_cast<const PedalDevice*>(&d);
  return p ? p->pedals() : nullptr;
}

std::shared_ptr<hal::HandStylus> handStylusOf(const Launcher::Device& d) {
  const auto* m = dynamic_cast<const MasterDevice*>(&d);
  return m ? m->hand() : nullptr;
}

std::uint16_t forcePortOf(const Launcher::Device& d) {
  const auto* f = dynamic_cast<const ForceDevice*>(&d);
  return f ? f->port() : 0;
}

std::unique_ptr<hal::ChildProcess> startHelper(const std::string& program, const char* env_var,
                                               std::vector<std::string> args, const std::filesystem::path& log) {
  args.insert(args.begin(), hal::ChildProcess::locate(program, env_var).string());
  hal::ChildProcessOptions options;
  options.capture_stdout = true;
  options.stderr_file = log;
  options.append_stderr = true;
  options.die_with_parent = true;
  return std::make_unique<hal::ChildProcess>(std::move(args), options);
}

}  // namespace aramis::control
