#pragma once
// Thin POSIX socket helpers shared by the MELFA link and the simulator: IPv4 addresses,
// TCP with deadlines, non-blocking UDP. The owning descriptor, waitReadable and
// setNonBlocking are those of aramis/hal/posix_io.hpp. Every wait has a deadline;
// nothing here blocks without one.
#include <netinet/in.h>

#include "aramis/hal/posix_io.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace aramis::hal::net {

using Clock = std::chrono::steady_clock;

// An IPv4 endpoint. resolve() takes dotted quads and "localhost"; throws std::runtime_error otherwise.
sockaddr_in resolve(const std::string& host, std::uint16_t port);
bool sameEndpoint(const sockaddr_in& a, const sockaddr_in& b);
std::string toString(const sockaddr_in& a);
std::uint16_t localPort(int fd);

// TCP: connect within `timeout`, or throw std::runtime_error naming the endpoint and errno.
UniqueFd tcpConnect(const sockaddr_in& to, std::chrono::milliseconds timeout);
UniqueFd tcpListen(const sockaddr_in& at);
// Writes all of `data` before `deadline`; false on error or timeout.
bool sendAll(int fd, std::span<const char> data, Clock::time_point deadline);
// One read of up to `max` bytes before `deadline`: the bytes, "" on orderly close (with `closed` set), nullopt on
// timeout or error.
std::optional<std::string> recvSome(int fd, std::size_t max, Clock::time_point deadline, bool& closed);

// UDP bound to `at` (port 0 = any free port), non-blocking.
UniqueFd udpBind(const sockaddr_in& at);
bool sendTo(int fd, std::span<const std::uint8_t> data, const sockaddr_in& to);
// Non-blocking receive: the datagram size (<= buffer size), or -1 when none is waiting.
long recvFrom(int fd, std::span<std::uint8_t> buffer, sockaddr_in& from);
}  // namespace aramis::hal::net
