#include "net.hpp"

#include <arpa/inet.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace aramis::hal::net {

namespace {

int remainingMs(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now()).count();
  if (left <= 0) return 0;
  return static_cast<int>((left + 999) / 1000);
}

sockaddr* asAddr(sockaddr_in& a) { return reinterpret_cast<sockaddr*>(&a); }  // NOLINT: the POSIX sockaddr idiom
const sockaddr* asAddr(const sockaddr_in& a) { return reinterpret_cast<const sockaddr*>(&a); }  // NOLINT

std::runtime_error sysError(const std::string& what) { return std::runtime_error(what + ": " + std::strerror(errno)); }

}  // namespace

sockaddr_in resolve(const std::string& host, std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  const std::string h = host == "localhost" ? "127.0.0.1" : host;
  if (::inet_pton(AF_INET, h.c_str(), &a.sin_addr) != 1)
    throw std::runtime_error("not an IPv4 address: '" + host + "' (use a dotted quad or localhost)");
  return a;
}

bool sameEndpoint(const sockaddr_in& a, const sockaddr_in& b) {
  return a.sin_addr.s_addr == b.sin_addr.s_addr && a.sin_port == b.sin_port;
}

std::string toString(const sockaddr_in& a) {
  char buf[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &a.sin_addr, buf, sizeof buf);
  return std::string(buf) + ":" + std::to_string(ntohs(a.sin_port));
}

std::uint16_t localPort(int fd) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd, asAddr(a), &len) != 0) throw sysError("getsockname");
  return ntohs(a.sin_port);
}

UniqueFd tcpConnect(const sockaddr_in& to, std::chrono::milliseconds timeout) {
  UniqueFd fd(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!fd.valid()) throw sysError("socket");
  setNonBlocking(fd.get(), "socket");
  const int one = 1;
  ::setsockopt(fd.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  if (::connect(fd.get(), asAddr(to), sizeof to) != 0) {
    if (errno != EINPROGRESS) throw sysError("connect to " + toString(to));
    pollfd p{fd.get(), POLLOUT, 0};
    const int r = ::poll(&p, 1, static_cast<int>(timeout.count()));
    if (r == 0)
      throw std::runtime_error("connect to " + toString(to) + ": no answer within " + std::to_string(timeout.count()) +
                               " ms");
    int err = 0;
    socklen_t len = sizeof err;
    ::getsockopt(fd.get(), SOL_SOCKET, SO_ERROR, &err, &len);
    if (r < 0 || err != 0) {
      errno = r < 0 ? errno : err;
      throw sysError("connect to " + toString(to));
    }
  }
  return fd;
}

UniqueFd tcpListen(const sockaddr_in& at) {
  UniqueFd fd(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!fd.valid()) throw sysError("socket");
  const int one = 1;
  ::setsockopt(fd.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd.get(), asAddr(at), sizeof at) != 0) throw sysError("bind TCP " + toString(at));
  if (::listen(fd.get(), 4) != 0) throw sysError("listen");
  setNonBlocking(fd.get(), "socket");
  return fd;
}

bool sendAll(int fd, std::span<const char> data, Clock::time_point deadline) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::send(fd, data.data() + done, data.size() - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return false;
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, remainingMs(deadline)) <= 0) return false;
  }
  return true;
}

std::optional<std::string> recvSome(int fd, std::size_t max, Clock::time_point deadline, bool& closed) {
  closed = false;
  std::string buf(max, '\0');
  for (;;) {
    const ssize_t n = ::recv(fd, buf.data(), max, 0);
    if (n > 0) {
      buf.resize(static_cast<std::size_t>(n));
      return buf;
    }
    if (n == 0) {
      closed = true;
      return std::string();
    }
    if (errno == ECONNRESET || errno == ECONNABORTED || errno == ENOTCONN || errno == EPIPE) {
      closed = true;  // the peer went away: say so, not "no reply within the timeout"
      return std::string();
    }
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return std::nullopt;
    if (!waitReadable(fd, deadline)) return std::nullopt;
  }
}

UniqueFd udpBind(const sockaddr_in& at) {
  UniqueFd fd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
  if (!fd.valid()) throw sysError("socket");
  if (::bind(fd.get(), asAddr(at), sizeof at) != 0) throw sysError("bind UDP " + toString(at));
  setNonBlocking(fd.get(), "socket");
  return fd;
}

bool sendTo(int fd, std::span<const std::uint8_t> data, const sockaddr_in& to) {
  return ::sendto(fd, data.data(), data.size(), MSG_NOSIGNAL, asAddr(to), sizeof to) ==
         static_cast<ssize_t>(data.size());
}

long recvFrom(int fd, std::span<std::uint8_t> buffer, sockaddr_in& from) {
  socklen_t len = sizeof from;
  const ssize_t n = ::recvfrom(fd, buffer.data(), buffer.size(), MSG_TRUNC, asAddr(from), &len);
  if (n < 0) return -1;
  return static_cast<long>(n);
}

}  // namespace aramis::hal::net
