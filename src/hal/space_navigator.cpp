#include "aramis/hal/space_navigator.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace aramis::hal {

SpaceNavigatorEvent decodeSpacenavEvent(const unsigned char* bytes) {
  std::int32_t words[8];
  std::memcpy(words, bytes, sizeof words);
  SpaceNavigatorEvent e;
  e.type = words[0];
  for (std::size_t i = 0; i < e.data.size(); ++i) e.data[i] = words[i + 1];
  return e;
}

SpaceNavigator::SpaceNavigator(SpaceNavigatorConfig config) : config_(std::move(config)) {}

bool SpaceNavigator::open() {
  close();
  fault_.clear();
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (config_.socket_path.empty() || config_.socket_path.size() >= sizeof addr.sun_path) {
    fault_ = "spacenav: socket path '" + config_.socket_path + "' is empty or too long";
    return false;
  }
  std::memcpy(addr.sun_path, config_.socket_path.c_str(), config_.socket_path.size() + 1);
  UniqueFd fd(::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!fd.valid()) {
    fault_ = "spacenav: cannot create a Unix socket: " + errnoText(errno);
    return false;
  }
  if (::connect(fd.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int error = errno;
    fault_ = "spacenav: cannot connect to spacenavd at " + config_.socket_path + ": " + errnoText(error) +
             (error == ENOENT || error == ECONNREFUSED ? " (is spacenavd running?)" : "");
    return false;
  }
  fd_ = std::move(fd);
  return true;
}

void SpaceNavigator::close() noexcept {
  fd_.reset();
  buffer_.clear();
  deflection_.fill(0);
  buttons_ = 0;
}

bool SpaceNavigator::readPending() {
  constexpr std::size_t kMaxBytesPerPoll = 64 * 1024;  // a flood never stalls the caller's thread
  char chunk[4096];
  std::size_t total = 0;
  while (total < kMaxBytesPerPoll) {
    const ssize_t n = ::read(fd_.get(), chunk, sizeof chunk);
    if (n > 0) {
      buffer_.append(chunk, static_cast<std::size_t>(n));
      total += static_cast<std::size_t>(n);
      continue;
    }
    if (n == 0) {
      fault_ = "spacenav: spacenavd closed the connection";
      return false;
    }
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return true;
    fault_ = "spacenav: read from spacenavd failed: " + errnoText(errno);
    return false;
  }
  return true;
}

int SpaceNavigator::poll(HandStylus& stylus, double elapsed_s) {
  if (!fd_.valid()) return 0;
  const bool alive = readPending();
  int taken = 0;
  std::size_t at = 0;
  for (; buffer_.size() - at >= kSpacenavEventBytes; at += kSpacenavEventBytes, ++taken)
    take(decodeSpacenavEvent(reinterpret_cast<const unsigned char*>(buffer_.data() + at)), stylus);
  buffer_.erase(0, at);
  if (!alive) {
    lost(fault_, stylus);
    return taken;
  }
  drive(stylus, elapsed_s);
  return taken;
}

void SpaceNavigator::take(const SpaceNavigatorEvent& e, HandStylus& stylus) {
  ++events_;
  if (e.type == 0) {
    for (std::size_t i = 0; i < deflection_.size(); ++i)
      deflection_[i] = std::abs(e.data[i]) <= config_.dead_band ? 0 : e.data[i];
    return;
  }
  if ((e.type != 1 && e.type != 2) || e.data[0] < 0 || e.data[0] >= 32) {
    ++skipped_;
    return;
  }
  const bool down = e.type == 1;
  const std::uint32_t bit = 1U << static_cast<unsigned>(e.data[0]);
  buttons_ = down ? (buttons_ | bit) : (buttons_ & ~bit);
  if (e.data[0] != 0) return;
  stylus.setButton(down);
  pressed_stylus_ = down;
}

void SpaceNavigator::lost(std::string why, HandStylus& stylus) {
  const std::string reason = std::move(why);  // a copy: `why` may be fault_, which close() clears
  close();
  fault_ = reason;
  if (pressed_stylus_) stylus.setButton(false);
  pressed_stylus_ = false;
  logLine("spacenav", reason.rfind("spacenav: ", 0) == 0 ? reason.substr(10) : reason);
}

void SpaceNavigator::drive(HandStylus& stylus, double elapsed_s) const {
  if (!std::isfinite(elapsed_s) || elapsed_s <= 0.0) return;
  const double dt = std::min(elapsed_s, kSpacenavMaxStep_s);
  const Eigen::Vector3d t(deflection_[0], deflection_[1], deflection_[2]);
  const Eigen::Vector3d r(deflection_[3], deflection_[4], deflection_[5]);
  if (!t.isZero()) stylus.moveBy(config_.translation_axes * t * (config_.mm_per_unit_s * dt));
  if (!r.isZero()) stylus.rotateBy(config_.rotation_axes * r * (config_.rad_per_unit_s * dt));
}

}  // namespace aramis::hal
