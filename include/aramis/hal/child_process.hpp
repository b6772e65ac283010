#pragma once
// The one launcher of child processes (the simulators and the force computer's helpers
// started by sim::SimRobotProcess, the control launcher and the tests): fork/exec with
// stdout through a pipe (read until a ready line), to a file or inherited, stderr to a
// file (appended or truncated) or inherited, optionally PR_SET_PDEATHSIG so that it gets
// SIGTERM when the thread that started it ends (no orphan survives a crash of the
// application). stop() sends SIGTERM, then SIGKILL after a grace period, and reaps it;
// the destructor stops it with the grace of its options (0: SIGKILL at once).
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "aramis/hal/posix_io.hpp"

namespace aramis::hal {

struct ChildProcessOptions {
  bool capture_stdout = false;                    // a pipe, read with waitForLine
  std::filesystem::path stdout_file;              // else stdout to this file (truncated); else inherited
  std::filesystem::path stderr_file;              // stderr to this file; empty: inherited
  bool append_stderr = false;                     // append to stderr_file instead of truncating it
  bool die_with_parent = false;                   // PR_SET_PDEATHSIG SIGTERM: ends when the starting thread ends
  std::chrono::milliseconds destroy_grace{2000};  // the destructor's stop(); 0: SIGKILL at once
};

class ChildProcess {
 public:
  // Starts argv[0] (a path) with `argv`. Throws std::runtime_error "cannot start <argv[0]>: <reason>" when it
  // cannot be started (no such file, not executable), or "cannot open <file> ..." for an output file.
  explicit ChildProcess(std::vector<std::string> argv, ChildProcessOptions options = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Reads the captured stdout until a line containing `marker` (returned, without its newline) or `timeout`;
  // throws std::runtime_error naming the program when it ends ("ended before it was ready") or stays silent
  // ("printed no '<marker>' line in time").
  std::string waitForLine(const std::string& marker, std::chrono::milliseconds timeout);
  // Closes the read end of the captured stdout (what the child writes there afterwards fails with EPIPE).
  void closeStdout() { out_.reset(); }

  bool running();  // reaps it when it has ended
  pid_t pid() const { return pid_; }
  const std::string& name() const { return name_; }
  void signal(int sig) const;
  // Waits up to `timeout` for it to end, else SIGKILL; returns the exit code (-1 when it ended by a signal,
  // was killed here, or was not started).
  int wait(std::chrono::milliseconds timeout);
  // SIGTERM, then wait(grace); the exit code when it had already ended.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(2000));

  // $ENV_VAR, else `name` beside the running executable or where the build tree puts it (tools/, src/sim/, seen
  // from the folders of the test and tool programs). Throws std::runtime_error "<name> not found beside
  // <executable> (set <ENV_VAR>)".
  static std::filesystem::path locate(const std::string& name, const char* env_var);

 private:
  void kill();

  std::string name_;
  ChildProcessOptions options_;
  pid_t pid_ = -1;
  UniqueFd out_;
  std::string buffered_;
  int status_ = -1;
};

}  // namespace aramis::hal
