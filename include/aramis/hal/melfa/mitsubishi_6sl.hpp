#pragma once
// Mitsubishi6SL (thesis 3.5): a MELFA RV-6SL on a CRn-500/CR750/CR800 controller.
// The data link is the R3 text protocol over TCP (servos, program, status); the
// real-time link streams joints in 196-byte MXT packets over UDP, one per
// controller cycle (docs/protocols/melfa.md names every fact used).
//
// Safety: every R3 request has a reply timeout; tick() never blocks (non-blocking
// UDP) and counts a reply lost when none came within `lost_after_cycles`; after
// `max_consecutive_lost` lost replies, `max_malformed` bad datagrams in a row, a
// joint- or speed-limit violation of a command, or a data-link timeout, the link
// goes to the safe state (END packet, servos off over the data link), enters
// LinkState::Fault and logs one line naming the robot, the cause and the cycle.
// Datagrams from any address but the configured controller's are ignored and counted.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "aramis/hal/robot.hpp"

namespace aramis::hal {

struct Mitsubishi6SLConfig {
  std::string name = "melfa6sl";  // for log lines: "right", "track 1", ...
  std::string host = "127.0.0.1";
  std::uint16_t tcp_port = 10001;  // R3 data link
  std::uint16_t udp_port = 10000;  // MXT real-time
  int robot = 1, slot = 1;         // R3 request prefix
  std::string client = "ARAMIS";   // OPEN=<client>
  // The controller program that runs `Mxt 1,1,<filter>`; uploaded over the data link when `upload_program`.
  std::string program = "MXTJ";
  bool upload_program = true;
  std::vector<std::string> program_lines = {"1 OPEN \"ENET:2\" AS #1", "2 MXT 1,1,0", "3 HLT", "4 END"};
  std::chrono::milliseconds connect_timeout{2000};
  std::chrono::milliseconds reply_timeout{500};      // every R3 request
  std::chrono::milliseconds servo_on_timeout{5000};  // DSTATE polling after SRVON
  std::chrono::milliseconds realtime_timeout{500};   // first MXT reply after the NULL packet
  double cycle_ms = 0.0;                             // controller cycle; 0 = the robot description's
  double lost_after_cycles = 2.0;                    // a reply later than this is counted lost
  std::uint32_t max_consecutive_lost = 10;           // then: fault "controller stopped answering"
  std::uint32_t max_malformed = 20;                  // bad datagrams in a row from the controller: fault
  double speed_tolerance = 1e-6;                     // relative slack on the joint speed limit
  // Where log lines go (default: stderr with the prefix "aramis: ").
  std::function<void(const std::string&)> log;
};

// What the real-time link has seen (for statistics, tests and the CLI).
struct MxtStats {
  std::uint64_t sent = 0;         // MOVE packets
  std::uint64_t replies = 0;      // valid replies from the controller
  std::uint64_t lost = 0;         // replies not received in time
  std::uint64_t late = 0;         // sends that came more than 1.5 controller cycles after the previous one
  std::uint64_t stale = 0;        // replies to an older packet (duplicated or reordered), ignored
  std::uint64_t malformed = 0;    // wrong size or command from the controller's address
  std::uint64_t foreign = 0;      // datagrams from any other address, ignored
  std::uint64_t end_sent = 0;     // END packets
  std::uint64_t idle = 0;         // controller cycles without a packet: the sum of the replies' TCount
  std::uint32_t last_ccount = 0;  // CCount of the last packet sent
};

class Mitsubishi6SL final : public Robot {
 public:
  Mitsubishi6SL(model::RobotDescription description, Mitsubishi6SLConfig config);
  ~Mitsubishi6SL() override;

  const model::RobotDescription& description() const override;
  LinkState state() const override;
  std::string lastFault() const override;

  void connect() override;
  void disconnect() noexcept override;
  void servosOn() override;
  void servosOff() override;
  bool servosAreOn() override;
  kinematics::Joints readJoints() override;

  void startRealTime() override;
  CycleResult tick(const kinematics::Joints& command) override;
  void stopRealTime() noexcept override;
  std::uint64_t commandCycle() override;  // the CCount of the next MOVE packet
  void safeStop() noexcept override;
  std::chrono::nanoseconds controllerCycle() const override;

  const MxtStats& stats() const;
  // One R3 request and its reply (throws LinkError on timeout or a QeR reply); for tools and tests.
  std::string request(const std::string& command);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aramis::hal
