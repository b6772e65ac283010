#pragma once
// A helper process of the simulated set-up (aramis-simamp, aramis-forced): started
// with fork/exec so that it gets SIGTERM when the thread that started it ends
// (PR_SET_PDEATHSIG: no orphan survives a crash of the application), stdout read
// through a pipe until a ready line, stderr appended to a log file or inherited.
// stop() (also the destructor) sends SIGTERM, then SIGKILL after a grace period,
// and reaps it.
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace aramis::control {

class ChildProcess {
 public:
  // Throws std::runtime_error when the executable cannot be started.
  ChildProcess(std::vector<std::string> argv, const std::filesystem::path& stderr_file = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Reads stdout until a line containing `marker` (returned) or `timeout`; throws std::runtime_error naming the
  // program when it ends or stays silent.
  std::string waitForLine(const std::string& marker, std::chrono::milliseconds timeout);
  bool running();  // reaps it when it has ended
  pid_t pid() const { return pid_; }
  const std::string& name() const { return name_; }
  // SIGTERM, up to `grace`, then SIGKILL; reaps. Returns the exit status (-1 when killed or not running).
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(2000));

  // $ENV_VAR, else `name` beside the running executable or in the build tree's tools/ folder.
  static std::filesystem::path locate(const std::string& name, const char* env_var);

 private:
  std::string name_;
  pid_t pid_ = -1;
  int out_ = -1;
  std::string buffered_;
  int status_ = -1;
};

}  // namespace aramis::control
