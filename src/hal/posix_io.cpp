#include "aramis/hal/posix_io.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace aramis::hal {

void UniqueFd::reset(int fd) noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
}

bool waitReadable(int fd, std::chrono::steady_clock::time_point deadline) {
  using Clock = std::chrono::steady_clock;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    pollfd p{fd, POLLIN, 0};
    // Round up so that a sub-millisecond remainder still waits instead of spinning.
    const int ms = left.count() <= 0 ? 0 : static_cast<int>(left.count()) + 1;
    const int n = ::poll(&p, 1, ms);
    if (n > 0) return true;
    if (n == 0) return false;
    if (errno != EINTR) return true;  // let the caller's read report the error
  }
}

bool waitReadable(int fd, std::chrono::nanoseconds timeout) {
  return waitReadable(fd, std::chrono::steady_clock::now() + timeout);
}

void setNonBlocking(int fd, const std::string& what) {
  const int flags = ::fcntl(fd, F_GETFL, 0);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0)
    throw std::system_error(errno, std::generic_category(), what + ": cannot set O_NONBLOCK");
}

std::string errnoText(int error) {
  char buffer[256] = {};
  // GNU strerror_r returns the message (possibly not in buffer).
  const char* text = ::strerror_r(error, buffer, sizeof buffer);
  return text ? std::string(text) : std::string("errno ") + std::to_string(error);
}

void logLine(const std::string& component, const std::string& message) {
  const std::string line = component + ": " + message + "\n";
  const ssize_t ignored = ::write(STDERR_FILENO, line.data(), line.size());
  (void)ignored;
}

double monotonicSeconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

}  // namespace aramis::hal
