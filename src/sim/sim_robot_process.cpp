#include "aramis/sim/sim_robot_process.hpp"

#include <cstdlib>

namespace aramis::sim {

namespace {

std::uint16_t field(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) throw SimulatorUnavailable("aramis-simrobot printed no port line: '" + json + "'");
  return static_cast<std::uint16_t>(std::strtoul(json.c_str() + at + key.size() + 3, nullptr, 10));
}

}  // namespace

SimRobotProcess::SimRobotProcess(const std::filesystem::path& executable, const std::vector<std::string>& extra,
                                 const std::filesystem::path& stderr_file, std::chrono::milliseconds timeout) {
  std::vector<std::string> args = {
      executable.string(), "--model", "melfa6sl", "--bind", "127.0.0.1", "--tcp", "0", "--udp", "0"};
  args.insert(args.end(), extra.begin(), extra.end());
  hal::ChildProcessOptions options;
  options.capture_stdout = true;
  options.stderr_file = stderr_file;
  options.die_with_parent = true;
  try {
    process_ = std::make_unique<hal::ChildProcess>(std::move(args), options);
  } catch (const std::exception& e) {
    throw SimulatorUnavailable(e.what());
  }
  std::string line;
  try {
    line = process_->waitForLine("", timeout);  // the first line: the ports
  } catch (const std::exception&) {
    // no line: field() names what it printed
  }
  process_->closeStdout();
  try {
    tcp_ = field(line, "tcp");
    udp_ = field(line, "udp");
  } catch (...) {
    stop();
    throw;
  }
}

SimRobotProcess::~SimRobotProcess() { stop(); }

pid_t SimRobotProcess::pid() const { return process_->pid(); }

int SimRobotProcess::stop() { return process_->stop(std::chrono::milliseconds(2000)); }

std::filesystem::path SimRobotProcess::locate() {
  try {
    return hal::ChildProcess::locate("aramis-simrobot", "ARAMIS_SIMROBOT");
  } catch (const std::exception& e) {
    throw SimulatorUnavailable(e.what());
  }
}

}  // namespace aramis::sim
