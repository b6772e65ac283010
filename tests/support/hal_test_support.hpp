#pragma once
// Helpers of the hal suite: a simulated controller process on free ports with its stderr in a file, a log sink
// for the link's log lines, and an independent R3 client written from docs/protocols/melfa.md (raw strings on a
// socket).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <functional>
#include <nlohmann/json.hpp>

#include "aramis/hal/melfa/mitsubishi_6sl.hpp"
#include "aramis/hal/posix_io.hpp"
#include "aramis/kinematics/frame.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/sim/sim_robot_process.hpp"
#include "wait_for.hpp"

#ifndef ARAMIS_SIMROBOT
#error "ARAMIS_SIMROBOT must name the aramis-simrobot binary"
#endif

namespace aramis::test {

inline constexpr double kDeg = kinematics::kPi / 180.0;

inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Sim {
 public:
  explicit Sim(std::vector<std::string> extra = {}) {
    static std::atomic<int> n{0};
    err_ = std::filesystem::temp_directory_path() /
           ("aramis_hal_sim." + std::to_string(::getpid()) + "." + std::to_string(n++) + ".err");
    proc_ = std::make_unique<sim::SimRobotProcess>(ARAMIS_SIMROBOT, extra, err_);
  }
  ~Sim() {
    proc_.reset();
    std::error_code ec;
    std::filesystem::remove(err_, ec);
  }
  std::uint16_t tcp() const { return proc_->tcpPort(); }
  std::uint16_t udp() const { return proc_->udpPort(); }
  std::string log() const { return readText(err_); }
  // Ends the process (flushes its last lines) and returns its log.
  std::string stopAndLog() {
    proc_->stop();
    return log();
  }

 private:
  std::filesystem::path err_;
  std::unique_ptr<sim::SimRobotProcess> proc_;
};

// A copy of the default set-up file with its "links" object edited, in a temporary directory.
class EditedSetUp {
 public:
  explicit EditedSetUp(const std::function<void(nlohmann::json&)>& edit) {
    const aramis::model::SetUp base = aramis::model::SetUp::loadNamed("default");
    std::ifstream in(base.file);
    nlohmann::json j = nlohmann::json::parse(in);
    edit(j);
    static int n = 0;
    file_ = std::filesystem::temp_directory_path() /
            ("aramis_links_" + std::to_string(::getpid()) + "_" + std::to_string(n++) + ".json");
    std::ofstream(file_) << j.dump(2);
  }
  ~EditedSetUp() {
    std::error_code ec;
    std::filesystem::remove(file_, ec);
  }
  EditedSetUp(const EditedSetUp&) = delete;
  EditedSetUp& operator=(const EditedSetUp&) = delete;
  model::SetUp load() const { return model::SetUp::load(file_); }
  std::string file() const { return file_.string(); }

 private:
  std::filesystem::path file_;
};

// Log lines of a link or ControlUnit, collected from any thread.
class LogSink {
 public:
  std::function<void(const std::string&)> fn() {
    return [this](const std::string& l) {
      const std::lock_guard<std::mutex> g(m_);
      lines_.push_back(l);
    };
  }
  std::string all() const {
    const std::lock_guard<std::mutex> g(m_);
    std::string s;
    for (const auto& l : lines_) s += l + "\n";
    return s;
  }

 private:
  mutable std::mutex m_;
  std::vector<std::string> lines_;
};

// The simulator's arguments for a robot standing at its track's home posture.
inline std::vector<std::string> homeArgs(const model::Track& t) {
  std::string home;
  for (int j = 0; j < 6; ++j) home += (j ? "," : "") + std::to_string(t.home[j] * 180 / kinematics::kPi);
  return {"--initial-deg", home};
}

// A MELFA link to a simulator a test started, connected and with the servos on. Its limits are generous: a
// starved simulator on a loaded machine is not a dead one here.
inline std::unique_ptr<hal::Mitsubishi6SL> connectedLink(const model::Track& t, const Sim& sim, LogSink& sink) {
  hal::Mitsubishi6SLConfig cfg;
  cfg.name = t.name;
  cfg.tcp_port = sim.tcp();
  cfg.udp_port = sim.udp();
  cfg.max_consecutive_lost = 100;
  cfg.reply_timeout = std::chrono::milliseconds(3000);
  cfg.realtime_timeout = std::chrono::milliseconds(3000);
  cfg.log = sink.fn();
  auto link = std::make_unique<hal::Mitsubishi6SL>(t.robot, cfg);
  link->connect();
  link->servosOn();
  return link;
}

// The independent R3 client: `1;1;<command>` on a TCP socket, one reply per request (docs/protocols/melfa.md).
class RawR3 {
 public:
  explicit RawR3(std::uint16_t port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ok_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;  // NOLINT
  }
  ~RawR3() { ::close(fd_); }
  RawR3(const RawR3&) = delete;
  RawR3& operator=(const RawR3&) = delete;
  bool connected() const { return ok_; }
  // "" when no reply came within one second.
  std::string ask(const std::string& command) {
    const std::string req = "1;1;" + command;
    if (::send(fd_, req.data(), req.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(req.size())) return "";
    if (!hal::waitReadable(fd_, std::chrono::milliseconds(1000))) return "";
    char buf[512];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
  }
  // The run-status byte of DSTATE (first two hex digits of the answer), or -1.
  int runStatus() {
    const std::string r = ask("DSTATE");
    if (r.size() < 5 || (r.rfind("QoK", 0) != 0 && r.rfind("Qok", 0) != 0)) return -1;
    return static_cast<int>(std::stoul(r.substr(3, 2), nullptr, 16));
  }

 private:
  int fd_ = -1;
  bool ok_ = false;
};

}  // namespace aramis::test
