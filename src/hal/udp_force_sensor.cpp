#include "aramis/hal/udp_force_sensor.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cerrno>

#include "aramis/hal/force_datagram.hpp"
#include "aramis/hal/robot.hpp"

namespace aramis::hal {

namespace {
constexpr const char* kSensorLog = "force-sensor";
}

UdpForceSensor::UdpForceSensor(UdpForceSensorConfig config)
    : config_(std::move(config)), samples_(std::make_unique<concurrency::Seqlock<Sample>[]>(kMaxInstrument + 1)) {
  const std::string where = config_.bind_host + ":" + std::to_string(config_.port);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(config_.port);
  if (::inet_pton(AF_INET, config_.bind_host.c_str(), &addr.sin_addr) != 1)
    throw LinkError("force sensor: '" + config_.bind_host + "' is not an IPv4 address");
  fd_.reset(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!fd_.valid() || ::bind(fd_.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0)
    throw LinkError("force sensor: cannot bind UDP " + where + ": " + errnoText(errno));
  socklen_t len = sizeof addr;
  ::getsockname(fd_.get(), reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
}

UdpForceSensor::~UdpForceSensor() { stop(); }

void UdpForceSensor::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    while (running_.load(std::memory_order_acquire)) {
      if (waitReadable(fd_.get(), std::chrono::milliseconds(5))) receiveAvailable();
    }
  });
}

void UdpForceSensor::stop() {
  running_.store(false, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

int UdpForceSensor::receiveAvailable() {
  int taken = 0;
  std::uint8_t buffer[2048];
  for (;;) {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n =
        ::recvfrom(fd_.get(), buffer, sizeof buffer, MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) return taken;  // EAGAIN: drained
    const std::uint64_t sender =
        (static_cast<std::uint64_t>(ntohl(from.sin_addr.s_addr)) << 16U) | ntohs(from.sin_port);
    take(buffer, static_cast<std::size_t>(n), sender);
    ++taken;
  }
}

void UdpForceSensor::take(const std::uint8_t* data, std::size_t size, std::uint64_t sender) {
  const auto d = decodeForceDatagram(std::span<const std::uint8_t>(data, size));
  bool ok = d.has_value();
  if (ok)
    for (const auto& e : d->entries) ok = ok && e.instrument >= 1 && e.instrument <= kMaxInstrument;
  if (!ok) {
    malformed_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (have_seq_) {
    const auto ahead = static_cast<std::int32_t>(d->seq - last_seq_);  // wraps correctly
    if (ahead <= 0) {
      stale_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    missing_.fetch_add(static_cast<std::uint64_t>(ahead - 1), std::memory_order_relaxed);
  }
  have_seq_ = true;
  last_seq_ = d->seq;
  sender_.store(sender, std::memory_order_relaxed);
  datagrams_.fetch_add(1, std::memory_order_relaxed);
  const double now = monotonicSeconds();
  for (const auto& e : d->entries)
    samples_[e.instrument].store(
        {static_cast<double>(e.fx), static_cast<double>(e.fy), static_cast<double>(e.fz), d->t_s, now, d->seq, 1});
}

std::optional<ForceReading> UdpForceSensor::latest(int instrument) {
  if (instrument < 1 || instrument > kMaxInstrument) return std::nullopt;
  const Sample s = samples_[instrument].load();
  if (s.valid == 0 || monotonicSeconds() - s.recv_s > config_.staleness_s) return std::nullopt;
  ForceReading r;
  r.instrument = instrument;
  r.force_N = kinematics::Vector3(s.fx, s.fy, s.fz);
  r.t_s = s.t_s;
  r.seq = s.seq;
  return r;
}

void UdpForceSensor::resetOffsets() {
  const std::uint64_t sender = sender_.load(std::memory_order_relaxed);
  if (sender == 0) {
    logLine(kSensorLog, "offset reset: no force datagram received yet, nothing to reset");
    return;
  }
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = htonl(static_cast<std::uint32_t>(sender >> 16U));
  to.sin_port = htons(static_cast<std::uint16_t>(sender & 0xFFFFU));
  const auto packet = encodeForceControl(kForceControlResetOffsets);
  if (::sendto(fd_.get(), packet.data(), packet.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) < 0)
    logLine(kSensorLog, "offset reset: cannot send the control datagram: " + errnoText(errno));
}

UdpForceCounts UdpForceSensor::counts() const {
  return {datagrams_.load(std::memory_order_relaxed), malformed_.load(std::memory_order_relaxed),
          missing_.load(std::memory_order_relaxed), stale_.load(std::memory_order_relaxed)};
}

}  // namespace aramis::hal
