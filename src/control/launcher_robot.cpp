// Robot devices of the Launcher: a MELFA controller (Mitsubishi6SL), a Kuka KR6/2 server (KukaKR6), or the
// simulator of either, speaking the same protocol (aramis-simrobot, aramis-simkuka).
#include <string>

#include "aramis/hal/kuka/kuka_kr6.hpp"
#include "aramis/hal/melfa/mitsubishi_6sl.hpp"
#include "aramis/sim/sim_robot_process.hpp"
#include "launcher_devices.hpp"

namespace aramis::control {

namespace {

// What the unit gets: the launcher keeps the link (and its connection) when the unit ends.
class BorrowedRobot final : public hal::Robot {
 public:
  explicit BorrowedRobot(hal::Robot& link) : link_(link) {}
  const model::RobotDescription& description() const override { return link_.description(); }
  hal::LinkState state() const override { return link_.state(); }
  std::string lastFault() const override { return link_.lastFault(); }
  void connect() override { link_.connect(); }
  void disconnect() noexcept override { link_.stopRealTime(); }  // the connection is the launcher's
  void servosOn() override { link_.servosOn(); }
  void servosOff() override { link_.servosOff(); }
  bool servosAreOn() override { return link_.servosAreOn(); }
  kinematics::Joints readJoints() override { return link_.readJoints(); }
  void startRealTime() override { link_.startRealTime(); }
  hal::CycleResult tick(const kinematics::Joints& command) override { return link_.tick(command); }
  void stopRealTime() noexcept override { link_.stopRealTime(); }
  void safeStop() noexcept override { link_.safeStop(); }
  std::chrono::nanoseconds controllerCycle() const override { return link_.controllerCycle(); }
  std::uint64_t commandCycle() override { return link_.commandCycle(); }

 private:
  hal::Robot& link_;
};

std::string jointDegrees(const kinematics::Joints& q) {
  std::string out;
  for (int j = 0; j < kinematics::kRobotDof; ++j) out += (j ? "," : "") + std::to_string(kinematics::rad2deg(q[j]));
  return out;
}

class RobotDevice final : public Launcher::Device {
 public:
  RobotDevice(const DeviceContext& c, const RobotLinkSettings& r) : track_(c.setup.track(r.track)), r_(r), c_(c) {
    kind = DeviceKind::Robot;
    track = r.track;
    name = "track " + std::to_string(r.track) + " (" + track_.name + ")";
    key = r.key;
    simulated = r.simulated;
  }
  ~RobotDevice() override { disconnect(); }

  void connect() override {
    if (connected() && link_->state() != hal::LinkState::Fault) return;
    disconnect();
    if (kuka()) {
      connectKuka();
    } else {
      connectMelfa();
    }
    try {
      link_->connect();
      link_->readJoints();  // the controller answers on the data link
    } catch (const std::exception& e) {
      const std::string cause = e.what();
      disconnect();
      throw LaunchError(name, key + (kuka() ? ".serial" : ".controller"), cause);
    }
  }

  void disconnect() noexcept override {
    if (link_) link_->disconnect();
    link_.reset();
    melfa_sim_.reset();
    kuka_sim_.reset();
    servos_ = false;
  }

  bool connected() const override { return link_ != nullptr; }

  void servosOn() override {
    if (!link_) return;
    try {
      if (link_->state() == hal::LinkState::Fault) link_->connect();
      link_->servosOn();
      servos_ = true;
    } catch (const std::exception& e) {
      throw LaunchError(name, key, std::string("servos would not switch on: ") + e.what());
    }
  }

  void servosOff() noexcept override {
    if (!link_) return;
    try {
      link_->servosOff();
    } catch (...) {
    }
    servos_ = false;
  }

  void attach(ControlUnit& unit) override {
    if (link_) unit.attachRobot(track, std::make_unique<BorrowedRobot>(*link_));
  }

  DeviceState state(const ControlUnit* unit) const override {
    if (!link_) return fault.empty() ? DeviceState::Disconnected : DeviceState::Fault;
    if (unit != nullptr) {
      const RobotSample s = unit->robot(track);
      if (s.link == hal::LinkState::Fault) return DeviceState::Fault;
      if (s.running && s.link == hal::LinkState::RealTime) return DeviceState::RealTime;
    } else if (link_->state() == hal::LinkState::Fault) {
      return DeviceState::Fault;
    }
    return servos_ ? DeviceState::ServosOn : DeviceState::Connected;
  }

  std::string where() const override {
    if (kuka()) return (simulated ? "simulated (aramis-simkuka) " : "") + kuka_device_;
    if (simulated)
      return melfa_sim_ ? "simulated (aramis-simrobot) 127.0.0.1 tcp " + std::to_string(melfa_sim_->tcpPort()) +
                              " udp " + std::to_string(melfa_sim_->udpPort())
                        : "simulated (aramis-simrobot)";
    return r_.controller + " tcp " + std::to_string(r_.tcp_port) + " udp " + std::to_string(r_.udp_port);
  }

  std::vector<pid_t> pids() const override {
    std::vector<pid_t> out;
    if (melfa_sim_) out.push_back(melfa_sim_->pid());
    if (kuka_sim_) out.push_back(kuka_sim_->pid());
    return out;
  }

 private:
  bool kuka() const { return track_.robot.name == "kr6"; }

  kinematics::Joints initial() const {
    const auto it = c_.options.initial.find(track);
    return it == c_.options.initial.end() ? track_.home : it->second;
  }

  std::filesystem::path logFile(const std::string& program) const {
    if (c_.options.log_dir.empty()) return {};
    return c_.options.log_dir / (program + "-track" + std::to_string(track) + ".log");
  }

  void connectMelfa() {
    hal::Mitsubishi6SLConfig cfg;
    cfg.name = name;
    cfg.host = r_.controller;
    cfg.tcp_port = r_.tcp_port;
    cfg.udp_port = r_.udp_port;
    cfg.max_consecutive_lost = r_.max_consecutive_lost;
    cfg.reply_timeout = cfg.realtime_timeout = r_.reply_timeout;
    if (simulated) {
      try {
        melfa_sim_ = std::make_unique<sim::SimRobotProcess>(
            sim::SimRobotProcess::locate(), std::vector<std::string>{"--initial-deg", jointDegrees(initial())},
            logFile("aramis-simrobot"));
      } catch (const std::exception& e) {
        throw LaunchError(name, key + ".simulated", std::string("the simulator would not start: ") + e.what());
      }
      cfg.host = "127.0.0.1";
      cfg.tcp_port = melfa_sim_->tcpPort();
      cfg.udp_port = melfa_sim_->udpPort();
    }
    link_ = std::make_unique<hal::Mitsubishi6SL>(track_.robot, cfg);
  }

  void connectKuka() {
    hal::KukaLinkConfig cfg = r_.kuka;
    if (simulated) {
      try {
        kuka_sim_ = startHelper("aramis-simkuka", "ARAMIS_SIMKUKA", {"--pty"}, logFile("aramis-simkuka"));
        const std::string line = kuka_sim_->waitForLine("pty", std::chrono::milliseconds(5000));
        const auto at = line.find("/dev/");
        cfg.device = line.substr(at, line.find('"', at) - at);
      } catch (const std::exception& e) {
        throw LaunchError(name, key + ".simulated", std::string("the simulator would not start: ") + e.what());
      }
    }
    kuka_device_ = cfg.device;
    link_ = std::make_unique<hal::KukaKR6>(track_.robot, cfg);
  }

  const model::Track& track_;
  RobotLinkSettings r_;
  DeviceContext c_;
  std::unique_ptr<hal::Robot> link_;
  std::unique_ptr<sim::SimRobotProcess> melfa_sim_;
  std::unique_ptr<hal::ChildProcess> kuka_sim_;
  std::string kuka_device_;
  bool servos_ = false;
};

}  // namespace

std::unique_ptr<Launcher::Device> makeRobotDevice(const DeviceContext& c, const RobotLinkSettings& r) {
  return std::make_unique<RobotDevice>(c, r);
}

}  // namespace aramis::control
