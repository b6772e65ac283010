#pragma once
// Small POSIX helpers shared by the device links and simulators (the one copy of each):
// an owning file descriptor, waiting for readability with a deadline, O_NONBLOCK, and
// one-line log messages. The sockets of src/hal/net.hpp build on these.
#include <chrono>
#include <string>

namespace aramis::hal {

// Owns a file descriptor; closes it on destruction. Move-only.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() { reset(); }
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept {
    if (this != &other) reset(other.release());
    return *this;
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }
  void reset(int fd = -1) noexcept;

 private:
  int fd_ = -1;
};

// Waits until `fd` is readable or `deadline` (EINTR restarts with the rest of the time).
// Returns true when readable (or hung up / in error: the next read tells which).
bool waitReadable(int fd, std::chrono::steady_clock::time_point deadline);
// The same with a timeout from now.
bool waitReadable(int fd, std::chrono::nanoseconds timeout);

// Sets O_NONBLOCK; throws std::system_error naming `what` on failure.
void setNonBlocking(int fd, const std::string& what);

// "strerror(errno)" of the calling thread, thread-safe.
std::string errnoText(int error);

// One log line on stderr, "<component>: <message>\n", written with one write() so
// that lines of concurrent threads and processes do not interleave.
void logLine(const std::string& component, const std::string& message);

// Seconds of CLOCK_MONOTONIC (the sender clock of the force datagrams, docs/protocols/force.md).
double monotonicSeconds();

}  // namespace aramis::hal
