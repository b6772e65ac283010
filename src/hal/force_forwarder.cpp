#include "aramis/hal/force_forwarder.hpp"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <string>

#include "aramis/hal/force_datagram.hpp"
#include "aramis/hal/robot.hpp"

namespace aramis::hal {

namespace {

constexpr const char* kForwarderLog = "aramis-forced";
constexpr int kMaxRecordsPerWake = 512;  // bounded work per wake-up, so control and stall checks keep running

UniqueFd connectUdp(const std::string& host, std::uint16_t port) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &found); rc != 0)
    throw LinkError("force forwarder: cannot resolve UDP destination " + host + ":" + service + ": " +
                    ::gai_strerror(rc));
  UniqueFd fd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
  const bool ok = fd.valid() && ::connect(fd.get(), found->ai_addr, found->ai_addrlen) == 0;
  const int error = errno;
  ::freeaddrinfo(found);
  if (!ok) throw LinkError("force forwarder: UDP socket to " + host + ":" + service + ": " + errnoText(error));
  return fd;
}

}  // namespace

ForceForwarder::ForceForwarder(std::unique_ptr<CanSource> source, AmplifierConfig amplifiers, ForwarderConfig config)
    : source_(std::move(source)),
      decoder_(std::move(amplifiers)),
      config_(std::move(config)),
      udp_(connectUdp(config_.udp_host, config_.udp_port)) {
  int max_instrument = 0;
  for (const AmplifierChannelSet& set : decoder_.config().instruments)
    max_instrument = std::max(max_instrument, set.instrument);
  buckets_.resize(static_cast<std::size_t>(max_instrument) + 1);
  packet_.reserve(64);
}

ForceForwarder::~ForceForwarder() = default;

void ForceForwarder::run(const std::atomic<bool>& stop, std::atomic<bool>& reset_offsets) {
  const double start = monotonicSeconds();
  last_frame_s_ = start;
  for (auto& b : buckets_) b = {config_.flood_factor * config_.rate_hz * 0.05 + 1.0, start};
  logLine(kForwarderLog,
          "forwarding " + source_->describe() + " to udp:" + config_.udp_host + ":" + std::to_string(config_.udp_port));
  while (!stop.load(std::memory_order_acquire)) {
    pollfd fds[2] = {{source_open_ ? source_->fd() : -1, POLLIN, 0}, {udp_.get(), POLLIN, 0}};
    const int n = ::poll(fds, 2, 10);
    const double now = monotonicSeconds();
    if (n > 0 && (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) != 0) drainSource(now);
    if (n > 0 && (fds[1].revents & POLLIN) != 0) handleControl();
    if (reset_offsets.exchange(false, std::memory_order_acq_rel)) applyReset("signal");
    if (!source_open_) tryReconnect(now);
    checkStall(now);
  }
  logLine(kForwarderLog, "stopped: " + summaryJson());
}

void ForceForwarder::drainSource(double now) {
  can_frame frame{};
  for (int i = 0; i < kMaxRecordsPerWake; ++i) {
    const CanRead r = source_->read(frame);
    if (r == CanRead::WouldBlock) return;
    if (r == CanRead::Closed) {
      source_open_ = false;
      last_reconnect_s_ = now;
      logLine(kForwarderLog, "source " + source_->describe() + " closed; reconnecting every " +
                                 std::to_string(static_cast<int>(config_.reconnect_period_s * 1000)) + " ms");
      return;
    }
    ++counts_.records;
    if (r == CanRead::Malformed) {
      ++counts_.malformed;
      continue;
    }
    handleFrame(frame, now);
  }
}

void ForceForwarder::handleFrame(const can_frame& frame, double now) {
  ForceMeasurement m;
  const FrameVerdict v = decoder_.decode(frame, m);
  if (v != FrameVerdict::Measurement) {
    const DecoderCounts& d = decoder_.counts();
    counts_.unknown_id = d.unknown_id;
    counts_.wrong_length = d.wrong_length;
    counts_.not_data = d.not_data;
    return;
  }
  if (stalled_) {
    logLine(kForwarderLog, "resumed: frames from " + source_->describe() + " again after " +
                               std::to_string(now - last_frame_s_) + " s");
    stalled_ = false;
  }
  last_frame_s_ = now;
  if (!admit(m.instrument, now)) {
    ++counts_.dropped_flood;
    if (now - flood_logged_s_ >= 1.0) {
      logLine(kForwarderLog, "flood: frames above " + std::to_string(config_.flood_factor * config_.rate_hz) +
                                 " Hz per instrument dropped (" + std::to_string(counts_.dropped_flood) + " so far)");
      flood_logged_s_ = now;
    }
    return;
  }
  const ForceDatagramEntry entry{static_cast<std::uint16_t>(m.instrument), static_cast<float>(m.force_n[0]),
                                 static_cast<float>(m.force_n[1]), static_cast<float>(m.force_n[2])};
  encodeForceDatagram(seq_++, now, std::span<const ForceDatagramEntry>(&entry, 1), packet_);
  if (::send(udp_.get(), packet_.data(), packet_.size(), MSG_DONTWAIT) < 0)
    ++counts_.send_errors;  // receiver absent (ICMP refused) or buffer full: the next frame is newer anyway
  else
    ++counts_.forwarded;
}

bool ForceForwarder::admit(int instrument, double now) {
  Bucket& b = buckets_[static_cast<std::size_t>(instrument)];
  const double rate = config_.flood_factor * config_.rate_hz;
  const double capacity = rate * 0.05 + 1.0;  // a 50 ms burst
  b.tokens = std::min(capacity, b.tokens + (now - b.last_s) * rate);
  b.last_s = now;
  if (b.tokens < 1.0) return false;
  b.tokens -= 1.0;
  return true;
}

void ForceForwarder::handleControl() {
  std::uint8_t buffer[64];
  for (;;) {
    const ssize_t n = ::recv(udp_.get(), buffer, sizeof buffer, MSG_DONTWAIT);
    if (n < 0) return;  // EAGAIN, or an ICMP error of an earlier send: nothing to do
    const auto command = decodeForceControl(std::span<const std::uint8_t>(buffer, static_cast<std::size_t>(n)));
    if (command == kForceControlResetOffsets)
      applyReset("control datagram");
    else
      logLine(kForwarderLog, "ignored a control datagram of " + std::to_string(n) + " bytes (not a known command)");
  }
}

void ForceForwarder::applyReset(const char* why) {
  const int reset = decoder_.resetOffsets();
  ++counts_.offset_resets;
  logLine(kForwarderLog, std::string("offset reset (") + why + "): " + std::to_string(reset) + " instrument(s) zeroed");
}

void ForceForwarder::checkStall(double now) {
  if (stalled_ || !source_open_ || now - last_frame_s_ < config_.stall_timeout_s) return;
  stalled_ = true;
  ++counts_.stalls;
  logLine(kForwarderLog, "stall: no measurement frame from " + source_->describe() + " for " +
                             std::to_string(static_cast<int>(config_.stall_timeout_s * 1000)) + " ms; still waiting");
}

void ForceForwarder::tryReconnect(double now) {
  if (now - last_reconnect_s_ < config_.reconnect_period_s) return;
  last_reconnect_s_ = now;
  std::string error;
  if (source_->reopen(error)) {
    source_open_ = true;
    ++counts_.reconnects;
    last_frame_s_ = now;
    stalled_ = false;
    logLine(kForwarderLog, "reconnected to " + source_->describe());
  }
}

std::string ForceForwarder::summaryJson() const {
  const ForwarderCounts& c = counts_;
  char text[512];
  std::snprintf(text, sizeof text,
                "{\"records\":%llu,\"forwarded\":%llu,\"malformed\":%llu,\"unknown_id\":%llu,\"wrong_length\":%llu,"
                "\"not_data\":%llu,\"dropped_flood\":%llu,\"stalls\":%llu,\"reconnects\":%llu,\"send_errors\":%llu,"
                "\"offset_resets\":%llu}",
                static_cast<unsigned long long>(c.records), static_cast<unsigned long long>(c.forwarded),
                static_cast<unsigned long long>(c.malformed), static_cast<unsigned long long>(c.unknown_id),
                static_cast<unsigned long long>(c.wrong_length), static_cast<unsigned long long>(c.not_data),
                static_cast<unsigned long long>(c.dropped_flood), static_cast<unsigned long long>(c.stalls),
                static_cast<unsigned long long>(c.reconnects), static_cast<unsigned long long>(c.send_errors),
                static_cast<unsigned long long>(c.offset_resets));
  return text;
}

}  // namespace aramis::hal
