#pragma once
// Thin POSIX socket helpers shared by the MELFA link and the simulator: an owning
// descriptor, IPv4 addresses, TCP with deadlines, non-blocking UDP. Every wait has
// a deadline; nothing here blocks without one.
#include <netinet/in.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace aramis::hal::net {

using Clock = std::chrono::steady_clock;

class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(Fd&& o) noexcept : fd_(o.release()) {}
  Fd& operator=(Fd&& o) noexcept {
    if (this != &o) {
      reset();
      fd_ = o.release();
    }
    return *this;
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release() {
    const int f = fd_;
    fd_ = -1;
    return f;
  }
  void reset() noexcept;

 private:
  int fd_ = -1;
};

// An IPv4 endpoint. resolve() takes dotted quads and "localhost"; throws std::runtime_error otherwise.
sockaddr_in resolve(const std::string& host, std::uint16_t port);
bool sameEndpoint(const sockaddr_in& a, const sockaddr_in& b);
std::string toString(const sockaddr_in& a);
std::uint16_t localPort(int fd);

// TCP: connect within `timeout`, or throw std::runtime_error naming the endpoint and errno.
Fd tcpConnect(const sockaddr_in& to, std::chrono::milliseconds timeout);
Fd tcpListen(const sockaddr_in& at);
// Writes all of `data` before `deadline`; false on error or timeout.
bool sendAll(int fd, std::span<const char> data, Clock::time_point deadline);
// One read of up to `max` bytes before `deadline`: the bytes, "" on orderly close (with `closed` set), nullopt on
// timeout or error.
std::optional<std::string> recvSome(int fd, std::size_t max, Clock::time_point deadline, bool& closed);

// UDP bound to `at` (port 0 = any free port), non-blocking.
Fd udpBind(const sockaddr_in& at);
bool sendTo(int fd, std::span<const std::uint8_t> data, const sockaddr_in& to);
// Non-blocking receive: the datagram size (<= buffer size), or -1 when none is waiting.
long recvFrom(int fd, std::span<std::uint8_t> buffer, sockaddr_in& from);
// Waits until `fd` is readable or `deadline`; true when readable.
bool waitReadable(int fd, Clock::time_point deadline);

void setNonBlocking(int fd);

}  // namespace aramis::hal::net
