#pragma once
// The real operating room on one machine, for the launcher's tests: four aramis-simrobot processes started by
// hand as if they were MELFA controllers on the network, aramis-simamp and aramis-forced as if on the force
// computer, and a copy of the default set-up file that points at their addresses with every simulator switch
// off (docs/bringup.md).
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>

#include "aramis/control/control_unit.hpp"
#include "aramis/control/link_settings.hpp"
#include "aramis/hal/child_process.hpp"
#include "hal_test_support.hpp"

namespace aramis::test {

// A port nothing listens on (bound, read back, closed).
inline std::uint16_t deadPort(int type) {
  const int fd = ::socket(AF_INET, type, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("no free port");
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

inline std::string degreesOf(const kinematics::Joints& q) {
  std::string out;
  for (int j = 0; j < kinematics::kRobotDof; ++j) out += (j ? "," : "") + std::to_string(q[j] / kDeg);
  return out;
}

inline control::ControlUnitOptions quietUnit(LogSink& sink, const control::LinkSettings& links) {
  control::ControlUnitOptions o;
  o.realtime = false;
  o.lock_memory = false;
  o.log = sink.fn();
  return links.unitOptions(o);
}

// The hand-started controllers and force computer, and the set-up file naming them.
class HandStartedRoom {
 public:
  // `start`: where a track's controller starts (default its home posture); `more` edits the file further.
  explicit HandStartedRoom(const std::function<void(nlohmann::json&)>& more = {},
                           const std::map<int, kinematics::Joints>& start = {}) {
    const aramis::model::SetUp base = aramis::model::SetUp::loadNamed("default");
    for (const model::Track& t : base.tracks) {
      const auto it = start.find(t.id);
      const kinematics::Joints q = it == start.end() ? t.home : it->second;
      controllers_.push_back(std::make_unique<Sim>(std::vector<std::string>{"--initial-deg", degreesOf(q)}));
    }
    force_port_ = deadPort(SOCK_DGRAM);
    startForceComputer();
    file_ = std::make_unique<EditedSetUp>([&](nlohmann::json& j) {
      nlohmann::json robots = nlohmann::json::array();
      for (std::size_t i = 0; i < base.tracks.size(); ++i)
        robots.push_back({{"track", base.tracks[i].id},
                          {"simulated", false},
                          {"controller", "127.0.0.1"},
                          {"tcp_port", controllers_[i]->tcp()},
                          {"udp_port", controllers_[i]->udp()}});
      j["links"]["robots"] = robots;
      j["links"]["simulators"]["robots"] = false;
      j["links"]["simulators"]["amplifier"] = false;
      j["links"]["force"]["udp_port"] = force_port_;
      j["links"]["force"]["forwarder"] = "remote";
      if (more) more(j);
    });
  }
  ~HandStartedRoom() {
    forwarder_.reset();
    amplifier_.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  HandStartedRoom(const HandStartedRoom&) = delete;
  HandStartedRoom& operator=(const HandStartedRoom&) = delete;

  aramis::model::SetUp setup() const { return file_->load(); }
  std::string file() const { return file_->file(); }
  const Sim& controller(std::size_t i) const { return *controllers_.at(i); }

 private:
  void startForceComputer() {
    std::string pattern = (std::filesystem::temp_directory_path() / "aramis-room-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("no temporary directory");
    dir_ = pattern;
    const std::string socket = (dir_ / "amp.sock").string();
    hal::ChildProcessOptions options;
    options.capture_stdout = true;
    options.die_with_parent = true;
    amplifier_ = std::make_unique<hal::ChildProcess>(
        std::vector<std::string>{hal::ChildProcess::locate("aramis-simamp", "ARAMIS_SIMAMP").string(), "--seqpacket",
                                 socket, "--rate", "1220", "--instruments", "1,2,3", "--profile", "constant:0.5,-1,2"},
        options);
    amplifier_->waitForLine("seqpacket", std::chrono::milliseconds(5000));
    forwarder_ = std::make_unique<hal::ChildProcess>(
        std::vector<std::string>{hal::ChildProcess::locate("aramis-forced", "ARAMIS_FORCED").string(), "--can",
                                 "seqpacket:" + socket, "--udp", "127.0.0.1:" + std::to_string(force_port_), "--rate",
                                 "1220"},
        options);
  }

  std::vector<std::unique_ptr<Sim>> controllers_;
  std::filesystem::path dir_;
  std::unique_ptr<hal::ChildProcess> amplifier_, forwarder_;
  std::uint16_t force_port_ = 0;
  std::unique_ptr<EditedSetUp> file_;
};

}  // namespace aramis::test
