#include "aramis/control/launcher.hpp"

#include <cmath>
#include <thread>

#include "aramis/hal/simulated_instrument.hpp"
#include "launcher_devices.hpp"

namespace aramis::control {

const char* toString(DeviceKind k) {
  switch (k) {
    case DeviceKind::Robot: return "robot";
    case DeviceKind::Master: return "master";
    case DeviceKind::Forces: return "forces";
    case DeviceKind::Pedals: return "pedals";
  }
  return "?";
}

const char* toString(DeviceState s) {
  switch (s) {
    case DeviceState::Disconnected: return "disconnected";
    case DeviceState::Connecting: return "connecting";
    case DeviceState::Connected: return "connected";
    case DeviceState::ServosOn: return "servos on";
    case DeviceState::RealTime: return "real time";
    case DeviceState::Fault: return "fault";
  }
  return "?";
}

LaunchError::LaunchError(std::string device, std::string key, const std::string& cause)
    : std::runtime_error(device + ": " + cause + " (set-up key " + key + ")"),
      device_(std::move(device)),
      key_(std::move(key)) {}

Launcher::Launcher(const model::SetUp& setup, LinkSettings settings, LaunchOptions options)
    : setup_(setup), settings_(std::move(settings)), options_(std::move(options)) {
  const DeviceContext c{setup_, settings_, options_};
  if (options_.robots)
    for (const RobotLinkSettings& r : settings_.robots) devices_.push_back(makeRobotDevice(c, r));
  if (options_.masters)
    for (const PhantomLinkSettings& p : settings_.phantoms) devices_.push_back(makeMasterDevice(c, p));
  if (options_.forces && settings_.force.measure) devices_.push_back(makeForceDevice(c));
  if (options_.pedals) devices_.push_back(makePedalDevice(c));
}

Launcher::~Launcher() {
  if (unit_) unit_->stop();
  unit_ = nullptr;
  servosOff();
  disconnectAll();
}

std::size_t Launcher::size() const { return devices_.size(); }

Launcher::Device& Launcher::at(std::size_t i) const {
  if (i >= devices_.size()) throw std::out_of_range("no device " + std::to_string(i));
  return *devices_[i];
}

DeviceStatus Launcher::status(const Device& d) const {
  DeviceStatus s;
  s.kind = d.kind;
  s.track = d.track;
  s.name = d.name;
  s.key = d.key;
  s.where = d.where();
  s.simulated = d.simulated;
  s.state = d.state(unit_);
  s.fault = d.fault;
  // The central stop halts every robot thread: each robot is in its safe state, the reason is the unit's.
  if (unit_ != nullptr && d.kind == DeviceKind::Robot && d.connected() && unit_->emergencyStopped())
    s.state = DeviceState::Fault;
  if (unit_ != nullptr && s.state == DeviceState::Fault && d.kind == DeviceKind::Robot && s.fault.empty())
    s.fault = unit_->stopReason();
  return s;
}

std::vector<DeviceStatus> Launcher::devices() const {
  std::vector<DeviceStatus> out;
  out.reserve(devices_.size());
  for (const auto& d : devices_) out.push_back(status(*d));
  return out;
}

DeviceStatus Launcher::device(std::size_t i) const { return status(at(i)); }

void Launcher::connectDevice(Device& d) {
  if (unit_) throw std::logic_error("Launcher: connect while a unit runs on the devices");
  try {
    d.connect();
    d.fault.clear();
  } catch (const LaunchError& e) {
    d.fault = e.what();
    throw;
  }
}

void Launcher::connectAll() {
  for (auto& d : devices_)
    if (!d->connected()) connectDevice(*d);
}

bool Launcher::connect(std::size_t i) {
  try {
    connectDevice(at(i));
    return true;
  } catch (const LaunchError&) {
    return false;
  }
}

void Launcher::disconnect(std::size_t i) {
  if (unit_) throw std::logic_error("Launcher: disconnect while a unit runs on the devices");
  at(i).disconnect();
}

void Launcher::disconnectAll() noexcept {
  for (auto& d : devices_) d->disconnect();
}

void Launcher::simulate(std::size_t i) {
  Device& d = at(i);
  if (d.simulated) return;
  const DeviceContext c{setup_, settings_, options_};
  disconnect(i);
  switch (d.kind) {
    case DeviceKind::Robot: {
      for (RobotLinkSettings& r : settings_.robots)
        if (r.track == d.track) r.simulated = true;
      devices_[i] = makeRobotDevice(c, settings_.robot(d.track));
      break;
    }
    case DeviceKind::Master: {
      const std::string key = d.key;
      for (PhantomLinkSettings& p : settings_.phantoms)
        if (p.key == key) {
          p.simulated = true;
          devices_[i] = makeMasterDevice(c, p);
        }
      break;
    }
    case DeviceKind::Forces:
      settings_.simulators.amplifier = true;
      devices_[i] = makeForceDevice(c);
      break;
    case DeviceKind::Pedals:
      settings_.pedals.simulated = true;
      devices_[i] = makePedalDevice(c);
      break;
  }
}

void Launcher::servosOn() {
  for (auto& d : devices_) {
    if (!d->connected()) continue;
    try {
      d->servosOn();
    } catch (const LaunchError& e) {
      d->fault = e.what();
      throw;
    }
  }
}

void Launcher::servosOff() noexcept {
  if (unit_) return;
  for (auto& d : devices_) d->servosOff();
}

bool Launcher::allConnected() const {
  for (const auto& d : devices_)
    if (!d->connected()) return false;
  return true;
}

void Launcher::attach(ControlUnit& unit) {
  if (unit_) throw std::logic_error("Launcher: already attached to a unit");
  for (auto& d : devices_) d->attach(unit);
  if (options_.instruments)
    for (const model::Track& t : setup_.tracks)
      unit.attachInstrument(t.id, std::make_unique<hal::SimulatedInstrument>(t.instrument));
  unit_ = &unit;
}

void Launcher::detach() { unit_ = nullptr; }

void Launcher::waitReady(std::chrono::milliseconds timeout) const {
  if (!unit_) return;
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (const auto& d : devices_) {
    if (d->kind != DeviceKind::Robot || !d->connected()) continue;
    while (!unit_->robot(d->track).running) {
      if (unit_->emergencyStopped()) throw LaunchError(d->name, d->key, unit_->stopReason());
      if (std::chrono::steady_clock::now() > until)
        throw LaunchError(d->name, d->key, "no real-time stream within " + std::to_string(timeout.count()) + " ms");
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  if (!forces()) return;
  while (!forcesArrived()) {
    if (std::chrono::steady_clock::now() > until)
      throw LaunchError("forces", "links.force",
                        "no force reached the unit within " + std::to_string(timeout.count()) + " ms");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// The force thread has taken its first readings: every simulated instrument's, else any instrument's.
bool Launcher::forcesArrived() const {
  if (settings_.simulators.amplifier) {
    for (int k : settings_.simulators.instruments)
      if (!unit_->force(k).valid) return false;
    return true;
  }
  for (int k = 1; k <= 4; ++k)
    if (unit_->force(k).valid) return true;
  return false;
}

void Launcher::requireStartPosture(const std::map<int, kinematics::Joints>& start, double tolerance_deg) const {
  if (!unit_) return;
  for (const auto& [track, q] : start) {
    const RobotSample r = unit_->robot(track);
    for (int j = 0; j < kinematics::kRobotDof; ++j) {
      const double off = kinematics::rad2deg(std::abs(r.measured[static_cast<std::size_t>(j)] - q[j]));
      if (off <= tolerance_deg) continue;
      unit_->stop();
      throw LaunchError("track " + std::to_string(track), settings_.robot(track).key,
                        "joint " + std::to_string(j + 1) + " stands " + std::to_string(off) +
                            " deg from where the motion starts; move the robot there first");
    }
  }
}

void Launcher::launch(ControlUnit& unit, const collision::CollisionRules& rules) {
  connectAll();
  servosOn();
  attach(unit);
  unit.useCollisionGate(rules);
  unit.start();
  waitReady();
}

hal::FootPedals* Launcher::pedals() const {
  for (const auto& d : devices_)
    if (d->kind == DeviceKind::Pedals) return pedalsOf(*d);
  return nullptr;
}

std::shared_ptr<hal::HandStylus> Launcher::handStylus(std::size_t master_index) const {
  std::size_t k = 0;
  for (const auto& d : devices_) {
    if (d->kind != DeviceKind::Master) continue;
    if (k++ == master_index) return handStylusOf(*d);
  }
  return nullptr;
}

bool Launcher::forces() const {
  for (const auto& d : devices_)
    if (d->kind == DeviceKind::Forces && d->connected()) return true;
  return false;
}

std::uint16_t Launcher::forcePort() const {
  for (const auto& d : devices_)
    if (d->kind == DeviceKind::Forces) return forcePortOf(*d);
  return 0;
}

std::vector<pid_t> Launcher::helperPids() const {
  std::vector<pid_t> out;
  for (const auto& d : devices_)
    for (pid_t p : d->pids()) out.push_back(p);
  return out;
}

}  // namespace aramis::control
