#pragma once
// Kuka KR6/2 (EndoPAR, thesis 3.1.1): the serial link to the server on the Kuka
// controller, which polls for a new position every 20 ms in real-time mode and
// leaves real-time mode when a poll finds none. Protocol: docs/protocols/kuka.md
// (*assumed*: the original is not public); link settings: docs/formats/kuka-link.md.
//
// Safety: tick() re-checks joint and speed limits and refuses a violating command;
// a DROP from the server (missed cycle, limit), a reply watchdog expiry, a checksum
// storm or a line error all end in LinkState::Fault after safeStop() (RT 0, SRV 0).
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include "aramis/hal/kuka/kuka_protocol.hpp"
#include "aramis/hal/robot.hpp"
#include "aramis/hal/serial_port.hpp"

namespace aramis::hal {

struct KukaLinkConfig {
  std::string device = "/dev/ttyS0";
  int baud = 115200;
  std::chrono::milliseconds reply_timeout{100};  // request/reply outside real-time mode, and safeStop()
  int watchdog_cycles = 3;                       // real-time: no ACK for this many server cycles -> fault
  double send_period_fraction = 0.5;             // a POS at most every fraction x server cycle

  // Schema "aramis.kuka-link/1" (docs/formats/kuka-link.md); throws ConfigError naming file and key.
  static KukaLinkConfig load(const std::filesystem::path& file);
};

struct KukaLinkCounts {
  std::uint64_t positions_sent = 0;
  std::uint64_t acks = 0;
  std::uint64_t bad_frames = 0;  // checksum errors, noise and unparsable replies
};

class KukaKR6 final : public Robot {
 public:
  KukaKR6(model::RobotDescription description, KukaLinkConfig config);
  ~KukaKR6() override;

  const model::RobotDescription& description() const override { return description_; }
  LinkState state() const override { return state_; }
  std::string lastFault() const override { return fault_; }

  void connect() override;
  void disconnect() noexcept override;
  void servosOn() override;
  void servosOff() override;
  bool servosAreOn() override;
  kinematics::Joints readJoints() override;

  void startRealTime() override;
  CycleResult tick(const kinematics::Joints& command) override;
  void stopRealTime() noexcept override;
  std::uint64_t commandCycle() override;  // the server poll that will take the next POS
  void safeStop() noexcept override;
  std::chrono::nanoseconds controllerCycle() const override;

  KukaLinkCounts counts() const;

 private:
  struct Status {
    bool real_time = false;
    bool servo = false;
    kinematics::Joints joints = kinematics::Joints::Zero();
  };
  std::vector<std::string> request(const std::string& body, const std::string& expect);
  Status queryState();
  void send(const std::string& body);
  void pump();                            // reads the line into the frame reader
  void drainFrames(CycleResult& result);  // pump() and every complete real-time frame
  void handleRealTimeFrame(const std::vector<std::string>& t, CycleResult& result);
  [[noreturn]] void fail(const std::string& what);
  void requireState(LinkState wanted, const char* operation) const;
  std::string name() const { return "kuka " + description_.name + " on " + config_.device; }

  model::RobotDescription description_;
  KukaLinkConfig config_;
  std::unique_ptr<SerialPort> port_;
  kuka::FrameReader reader_;
  std::string inbox_;
  LinkState state_ = LinkState::Disconnected;
  std::string fault_;
  KukaLinkCounts counts_;
  std::uint64_t unparsable_ = 0;

  // Real-time mode.
  using Clock = std::chrono::steady_clock;
  Clock::time_point last_ack_{}, last_send_{};
  Clock::time_point rt_at_{};   // "OK RT 1": the first poll is one server cycle later
  bool pending_reply_ = false;  // an ACK that commandCycle() read before the tick
  kinematics::Joints last_sent_ = kinematics::Joints::Zero();
  kinematics::Joints measured_ = kinematics::Joints::Zero();
  std::uint64_t controller_cycle_ = 0;
  std::uint32_t seq_ = 0;
  std::uint32_t lost_ = 0;
  std::uint32_t late_ = 0;
  bool have_cycle_ = false;
};

}  // namespace aramis::hal
