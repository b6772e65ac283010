#pragma once
// The control computer's end of force acquisition (thesis 3.4.1 "Measure Forces"):
// receives the datagrams of aramis-forced (docs/protocols/force.md) on a non-blocking UDP
// socket and publishes the newest reading of each instrument through a Seqlock, so
// that the PHANToM and recorder threads read it without locks.
//
// Threading: exactly one thread receives, either the thread start() creates or a
// caller of receiveAvailable() (never both). latest(), resetOffsets() and the counts
// may be used from any thread.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "aramis/concurrency/seqlock.hpp"
#include "aramis/hal/force_sensor.hpp"
#include "aramis/hal/posix_io.hpp"

namespace aramis::hal {

struct UdpForceSensorConfig {
  std::string bind_host = "127.0.0.1";  // "0.0.0.0" to accept the second computer on any interface
  std::uint16_t port = 0;               // 0: an ephemeral port (see port())
  double staleness_s = 0.05;            // latest() gives nothing for a reading older than this (receive time)
};

struct UdpForceCounts {
  std::uint64_t datagrams = 0;  // well-formed datagrams
  std::uint64_t malformed = 0;  // wrong magic, size or instrument
  std::uint64_t missing = 0;    // sequence numbers skipped (lost datagrams)
  std::uint64_t stale = 0;      // datagrams older than one already received (reordered or duplicated): ignored
};

// One published reading (kept outside the class: the Seqlock needs a complete type).
struct UdpForceSample {
  double fx = 0, fy = 0, fz = 0;
  double t_s = 0;     // sender clock
  double recv_s = 0;  // receiver clock (monotonic), for the staleness limit
  std::uint32_t seq = 0;
  std::int32_t valid = 0;
};

class UdpForceSensor final : public ForceSensor {
 public:
  static constexpr int kMaxInstrument = 4;

  // Binds the socket; throws LinkError naming the address on failure.
  explicit UdpForceSensor(UdpForceSensorConfig config);
  ~UdpForceSensor() override;

  std::uint16_t port() const { return port_; }
  // Starts / stops the receiver thread.
  void start();
  void stop();
  // Receives every datagram waiting now (non-blocking); returns how many were taken.
  int receiveAvailable();

  std::optional<ForceReading> latest(int instrument) override;
  // Sends the reset-offsets control datagram to the forwarder that sent the last datagram;
  // without one yet it logs that nothing could be reset.
  void resetOffsets() override;
  int poll() override { return receiveAvailable(); }

  UdpForceCounts counts() const;

 private:
  using Sample = UdpForceSample;
  void take(const std::uint8_t* data, std::size_t size, std::uint64_t sender);

  UdpForceSensorConfig config_;
  UniqueFd fd_;
  std::uint16_t port_ = 0;
  std::unique_ptr<concurrency::Seqlock<Sample>[]> samples_;  // index = instrument
  std::atomic<std::uint64_t> sender_{0};                     // IPv4 address << 16 | port of the last sender
  std::atomic<std::uint64_t> datagrams_{0}, malformed_{0}, missing_{0}, stale_{0};
  bool have_seq_ = false;  // receiver thread only
  std::uint32_t last_seq_ = 0;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace aramis::hal
