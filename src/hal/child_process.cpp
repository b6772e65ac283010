#include "aramis/hal/child_process.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <thread>

namespace aramis::hal {

namespace {

UniqueFd openOutputFile(const std::filesystem::path& file, bool append, const std::string& what) {
  if (file.empty()) return {};
  UniqueFd fd(::open(file.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (append ? O_APPEND : O_TRUNC), 0644));
  if (!fd.valid()) throw std::runtime_error("cannot open " + file.string() + " for " + what + ": " + errnoText(errno));
  return fd;
}

struct ChildPipe {
  UniqueFd read, write;
};

ChildPipe makeChildPipe() {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe: " + errnoText(errno));
  return {UniqueFd(fds[0]), UniqueFd(fds[1])};
}

// The forked child: only async-signal-safe calls until exec. An exec that fails writes its errno on `status`.
[[noreturn]] void execChild(char* const* args, pid_t parent, bool die_with_parent, int out, int err, int status) {
  if (die_with_parent) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the parent (thread) is already gone
  }
  if (out >= 0) ::dup2(out, STDOUT_FILENO);
  if (err >= 0) ::dup2(err, STDERR_FILENO);
  ::execv(args[0], args);
  const int error = errno;
  const ssize_t ignored = ::write(status, &error, sizeof error);
  (void)ignored;
  ::_exit(127);
}

// The errno that the child's failed exec reported, or 0 once the exec closed the pipe.
int failedExecErrno(int status) {
  int error = 0;
  for (;;) {
    const ssize_t n = ::read(status, &error, sizeof error);
    if (n == static_cast<ssize_t>(sizeof error)) return error;
    if (n < 0 && errno == EINTR) continue;
    return 0;
  }
}

}  // namespace

ChildProcess::ChildProcess(std::vector<std::string> argv, ChildProcessOptions options)
    : name_(std::filesystem::path(argv.at(0)).filename().string()), options_(std::move(options)) {
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  ChildPipe out;
  UniqueFd out_file;
  if (options_.capture_stdout)
    out = makeChildPipe();
  else
    out_file = openOutputFile(options_.stdout_file, false, name_ + "'s stdout");
  const UniqueFd err = openOutputFile(options_.stderr_file, options_.append_stderr, name_ + "'s stderr");
  ChildPipe status = makeChildPipe();
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ == 0)
    execChild(args.data(), parent, options_.die_with_parent, out.write.valid() ? out.write.get() : out_file.get(),
              err.get(), status.write.get());
  if (pid_ < 0) throw std::runtime_error("cannot start " + argv[0] + ": " + errnoText(errno));
  status.write.reset();
  if (const int error = failedExecErrno(status.read.get()); error != 0) {
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
    throw std::runtime_error("cannot start " + argv[0] + ": " + errnoText(error));
  }
  out_ = std::move(out.read);
}

ChildProcess::~ChildProcess() {
  if (!running()) return;
  if (options_.destroy_grace.count() <= 0)
    kill();
  else
    stop(options_.destroy_grace);
}

std::string ChildProcess::waitForLine(const std::string& marker, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    for (std::size_t nl = buffered_.find('\n'); nl != std::string::npos; nl = buffered_.find('\n')) {
      std::string line = buffered_.substr(0, nl);
      buffered_.erase(0, nl + 1);
      if (line.find(marker) != std::string::npos) return line;
    }
    if (std::chrono::steady_clock::now() >= deadline)
      throw std::runtime_error(name_ + " printed no '" + marker + "' line in time");
    if (!out_.valid()) throw std::runtime_error(name_ + "'s stdout is not captured");
    if (!waitReadable(out_.get(), deadline)) continue;
    char buf[512];
    const ssize_t n = ::read(out_.get(), buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(name_ + " ended before it was ready");
    buffered_.append(buf, static_cast<std::size_t>(n));
  }
}

bool ChildProcess::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == pid_) {
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    pid_ = -1;
    return false;
  }
  return true;
}

void ChildProcess::signal(int sig) const {
  if (pid_ > 0) ::kill(pid_, sig);
}

void ChildProcess::kill() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, nullptr, 0);
  pid_ = -1;
  status_ = -1;
}

int ChildProcess::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) {
      kill();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status_;
}

int ChildProcess::stop(std::chrono::milliseconds grace) {
  if (!running()) return status_;
  signal(SIGTERM);
  return wait(grace);
}

std::filesystem::path ChildProcess::locate(const std::string& name, const char* env_var) {
  if (const char* env = std::getenv(env_var)) return env;
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const char* dir :
         {".", "../tools", "../../tools", "../../../tools", "../sim", "../src/sim", "../../src/sim"}) {
      const auto candidate = self.parent_path() / dir / name;
      if (std::filesystem::exists(candidate, ec)) return std::filesystem::weakly_canonical(candidate, ec);
    }
  }
  throw std::runtime_error(name + " not found beside " + self.string() + " (set " + env_var + ")");
}

}  // namespace aramis::hal
