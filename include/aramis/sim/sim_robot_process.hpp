#pragma once
// Starts aramis-simrobot as a child process on free ports and ends it (SIGTERM,
// then SIGKILL): for aramis-cli rt-bench and the tests. The process is a hal::ChildProcess.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "aramis/hal/child_process.hpp"

namespace aramis::sim {

// A simulated controller that could not be started (the aramis-simrobot binary is missing or failed before it
// reported its ports): for the caller, like a controller that does not answer (aramis-cli: exit 5).
class SimulatorUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SimRobotProcess {
 public:
  // Runs `executable --model melfa6sl --bind 127.0.0.1 --tcp 0 --udp 0 <extra>` with PR_SET_PDEATHSIG (the child
  // ends with the thread that started it, as --parent-pid would) and waits (up to `timeout`) for its port line.
  // stderr goes to `stderr_file` (truncated) when given. Throws SimulatorUnavailable.
  SimRobotProcess(const std::filesystem::path& executable, const std::vector<std::string>& extra = {},
                  const std::filesystem::path& stderr_file = {},
                  std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));
  ~SimRobotProcess();
  SimRobotProcess(const SimRobotProcess&) = delete;
  SimRobotProcess& operator=(const SimRobotProcess&) = delete;

  std::uint16_t tcpPort() const { return tcp_; }
  std::uint16_t udpPort() const { return udp_; }
  pid_t pid() const;
  // SIGTERM and wait; returns the exit status (or -1).
  int stop();

  // $ARAMIS_SIMROBOT, else aramis-simrobot beside the running executable or in ../sim from it.
  static std::filesystem::path locate();

 private:
  std::unique_ptr<hal::ChildProcess> process_;
  std::uint16_t tcp_ = 0, udp_ = 0;
};

}  // namespace aramis::sim
