#include "aramis/hal/can_source.hpp"

#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/un.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "aramis/hal/robot.hpp"

namespace aramis::hal {

namespace {

// Reads one packet; both source kinds deliver whole can_frame records per packet.
CanRead readRecord(int fd, can_frame& frame) {
  if (fd < 0) return CanRead::Closed;
  alignas(can_frame) unsigned char buffer[128];
  const ssize_t n = ::recv(fd, buffer, sizeof buffer, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return CanRead::WouldBlock;
    return CanRead::Closed;
  }
  if (n == 0) return CanRead::Closed;
  if (static_cast<std::size_t>(n) != sizeof(can_frame)) return CanRead::Malformed;
  std::memcpy(&frame, buffer, sizeof(can_frame));
  return CanRead::Frame;
}

class SocketCanSource final : public CanSource {
 public:
  explicit SocketCanSource(std::string iface) : iface_(std::move(iface)) {}
  std::string describe() const override { return "socketcan:" + iface_; }
  int fd() const override { return fd_.get(); }
  CanRead read(can_frame& frame) override { return readRecord(fd_.get(), frame); }
  bool reopen(std::string& error) override {
    fd_.reset();
    UniqueFd s(::socket(PF_CAN, SOCK_RAW, CAN_RAW));
    if (!s.valid()) return fail(error, "socket(PF_CAN)");
    ifreq ifr{};
    if (iface_.size() >= sizeof ifr.ifr_name) {
      error = describe() + ": interface name too long";
      return false;
    }
    std::memcpy(ifr.ifr_name, iface_.c_str(), iface_.size() + 1);
    if (::ioctl(s.get(), SIOCGIFINDEX, &ifr) < 0) return fail(error, "no such CAN interface");
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (::bind(s.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) return fail(error, "bind");
    fd_ = std::move(s);
    return true;
  }

 private:
  bool fail(std::string& error, const char* what) const {
    error = describe() + ": " + what + ": " + errnoText(errno);
    return false;
  }
  std::string iface_;
  UniqueFd fd_;
};

class SeqpacketCanSource final : public CanSource {
 public:
  explicit SeqpacketCanSource(std::string path) : path_(std::move(path)) {}
  std::string describe() const override { return "seqpacket:" + path_; }
  int fd() const override { return fd_.get(); }
  CanRead read(can_frame& frame) override { return readRecord(fd_.get(), frame); }
  bool reopen(std::string& error) override {
    fd_.reset();
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (path_.size() >= sizeof addr.sun_path) {
      error = describe() + ": path too long for a Unix socket";
      return false;
    }
    std::memcpy(addr.sun_path, path_.c_str(), path_.size() + 1);
    UniqueFd s(::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0));
    if (!s.valid() || ::connect(s.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) {
      error = describe() + ": connect: " + errnoText(errno);
      return false;
    }
    fd_ = std::move(s);
    return true;
  }

 private:
  std::string path_;
  UniqueFd fd_;
};

}  // namespace

std::unique_ptr<CanSource> openCanSource(const std::string& spec) {
  std::unique_ptr<CanSource> source;
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (rest.empty())
    throw std::invalid_argument("CAN source '" + spec + "': expected socketcan:IFACE or seqpacket:PATH");
  if (kind == "socketcan")
    source = std::make_unique<SocketCanSource>(rest);
  else if (kind == "seqpacket")
    source = std::make_unique<SeqpacketCanSource>(rest);
  else
    throw std::invalid_argument("CAN source '" + spec + "': unknown kind '" + kind +
                                "' (expected socketcan:IFACE or seqpacket:PATH)");
  std::string error;
  if (!source->reopen(error)) throw LinkError(error);
  return source;
}

}  // namespace aramis::hal
