#pragma once
// The simulated server on the Kuka controller (thesis 3.1.1; protocol in
// docs/protocols/kuka.md): the far end of KukaKR6 on a pseudo-terminal.
//   - polls every `cycle` in real-time mode: a poll that finds a new position since the
//     previous poll moves the model and answers "ACK <cycle> <seq> <joints>"; a poll that
//     finds none answers "DROP <cycle> MISSED" and leaves real-time mode;
//   - kinematic model: the measured joints follow the newest commanded position at no
//     more than each joint's maximum speed (an over-speed command is followed at the
//     limit); a position outside the KR6 joint limits answers "DROP <cycle> LIMIT <joint>"
//     and leaves real-time mode;
//   - servo state: real-time mode needs the servos on.
// Fault injection for tests: mute() (stops answering), injectNoise() (line noise).
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>

#include "aramis/hal/kuka/kuka_protocol.hpp"
#include "aramis/hal/posix_io.hpp"
#include "aramis/model/robot_description.hpp"

namespace aramis::sim {

// A pseudo-terminal pair made with posix_openpt: the simulator keeps the master, a link
// opens slave_path. The slave is also held open here (raw mode) so that the master never
// sees a hang-up between clients.
struct PseudoTerminal {
  hal::UniqueFd master;
  hal::UniqueFd slave_hold;
  std::string slave_path;
  // Throws std::runtime_error naming the failing call.
  static PseudoTerminal open();
};

struct KukaServerCounts {
  std::uint64_t cycles = 0;      // real-time polls
  std::uint64_t drops = 0;       // times real-time mode was left because of a miss or a limit
  std::uint64_t bad_frames = 0;  // garbage received from the client
};

class KukaServer {
 public:
  // Takes the master side of the line; `cycle` is the poll period (20 ms on the real server).
  KukaServer(model::RobotDescription robot, hal::UniqueFd line, std::chrono::microseconds cycle);
  ~KukaServer();
  KukaServer(const KukaServer&) = delete;
  KukaServer& operator=(const KukaServer&) = delete;

  void start();
  void stop();

  void mute(bool on) { mute_.store(on, std::memory_order_release); }
  void injectNoise(const std::string& bytes);  // written to the line at the next loop turn

  bool realTime() const { return real_time_.load(std::memory_order_acquire); }
  bool servosOn() const { return servo_.load(std::memory_order_acquire); }
  KukaServerCounts counts() const;

 private:
  void loop();
  void handle(const std::string& body, std::chrono::steady_clock::time_point now);
  void poll();
  void reply(const std::string& body);

  model::RobotDescription robot_;
  hal::UniqueFd line_;
  std::chrono::microseconds cycle_;
  std::thread thread_;
  std::atomic<bool> running_{false}, mute_{false}, real_time_{false}, servo_{false};
  std::atomic<std::uint64_t> cycles_{0}, drops_{0}, bad_{0};
  std::mutex noise_mutex_;  // test-only path, never taken by a link
  std::string noise_;

  // Server thread only.
  hal::kuka::FrameReader reader_;
  kinematics::Joints measured_;
  kinematics::Joints target_;
  std::uint32_t target_seq_ = 0;
  bool fresh_ = false;  // a new position arrived since the previous poll
  std::uint64_t cycle_count_ = 0;
  std::chrono::steady_clock::time_point next_poll_{};
};

}  // namespace aramis::sim
