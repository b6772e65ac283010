#pragma once
// Helpers of the device tests: child processes with their output in files, temporary
// directories, and waiting for a condition with a deadline (never an unbounded wait).
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "aramis/hal/child_process.hpp"

namespace aramis::test {

inline std::filesystem::path makeTempDir(const std::string& tag) {
  std::string pattern = (std::filesystem::temp_directory_path() / ("aramis-" + tag + "-XXXXXX")).string();
  if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Polls `condition` every 5 ms until it holds or `timeout` passes.
inline bool eventually(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return condition();
}

// A child process (hal::ChildProcess) whose stdout and stderr go to files in `dir`, killed at once when the test
// ends before it.
class ChildProcess : public hal::ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& dir, const std::string& name)
      : hal::ChildProcess(argv, options(dir, name)), out_(dir / (name + ".out")), err_(dir / (name + ".err")) {}

  // Sends SIGTERM and waits up to `timeout`; returns the exit code (-1 if it had to be killed).
  int stop(std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
    return hal::ChildProcess::stop(timeout);
  }
  std::string out() const { return readFile(out_); }
  std::string err() const { return readFile(err_); }

 private:
  static hal::ChildProcessOptions options(const std::filesystem::path& dir, const std::string& name) {
    hal::ChildProcessOptions o;
    o.stdout_file = dir / (name + ".out");
    o.stderr_file = dir / (name + ".err");
    o.destroy_grace = std::chrono::milliseconds(0);
    return o;
  }

  std::filesystem::path out_, err_;
};

}  // namespace aramis::test
