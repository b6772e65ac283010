#include "aramis/sim/sim_robot_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;  // NOLINT: POSIX

namespace aramis::sim {

namespace {

std::string readLine(int fd, std::chrono::milliseconds timeout) {
  std::string line;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (line.find('\n') == std::string::npos) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
    char buf[256];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    line.append(buf, static_cast<std::size_t>(n));
  }
  return line;
}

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
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int out[2];
  if (::pipe2(out, O_CLOEXEC) != 0) throw SimulatorUnavailable("pipe: " + std::string(std::strerror(errno)));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], STDOUT_FILENO);
  if (!stderr_file.empty())
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int rc = ::posix_spawn(&pid_, executable.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(out[1]);
  if (rc != 0) {
    ::close(out[0]);
    pid_ = -1;
    throw SimulatorUnavailable("cannot start " + executable.string() + ": " + std::strerror(rc));
  }
  const std::string line = readLine(out[0], timeout);
  ::close(out[0]);
  try {
    tcp_ = field(line, "tcp");
    udp_ = field(line, "udp");
  } catch (...) {
    stop();
    throw;
  }
}

SimRobotProcess::~SimRobotProcess() { stop(); }

int SimRobotProcess::stop() {
  if (pid_ <= 0) return -1;
  ::kill(pid_, SIGTERM);
  int status = 0;
  for (int i = 0; i < 200; ++i) {
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  return -1;
}

std::filesystem::path SimRobotProcess::locate() {
  if (const char* env = std::getenv("ARAMIS_SIMROBOT")) return env;
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const auto& candidate :
         {self.parent_path() / "aramis-simrobot", self.parent_path() / "../sim/aramis-simrobot",
          self.parent_path() / "../src/sim/aramis-simrobot", self.parent_path() / "../../src/sim/aramis-simrobot"})
      if (std::filesystem::exists(candidate, ec)) return std::filesystem::weakly_canonical(candidate, ec);
  }
  throw SimulatorUnavailable("aramis-simrobot not found beside " + self.string() + " (set ARAMIS_SIMROBOT)");
}

}  // namespace aramis::sim
