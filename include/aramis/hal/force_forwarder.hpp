#pragma once
// The force-acquisition loop of the thesis' second computer (thesis 2.8, 3.4.1):
// reads amplifier frames from a CanSource, calibrates them and forwards one
// datagram (docs/protocols/force.md) per accepted measurement frame to the control computer.
// aramis-forced is a thin main() around it (docs/protocols/force.md).
//
// Faults keep it running: a stalled source is reported once per stall and again when
// frames resume; a closed source is reopened every reconnect period; a flood beyond
// the frame budget (flood_factor x rate_hz per instrument, a token bucket) is dropped
// and counted; malformed records and frames with unknown IDs or a wrong DLC are
// ignored and counted.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "aramis/hal/can_source.hpp"
#include "aramis/hal/force_amplifier.hpp"

namespace aramis::hal {

struct ForwarderConfig {
  std::string udp_host = "127.0.0.1";
  std::uint16_t udp_port = 0;
  double rate_hz = 1220.0;       // nominal frame rate per instrument (thesis 2.6)
  double flood_factor = 2.0;     // frames above flood_factor * rate_hz per instrument are dropped
  double stall_timeout_s = 0.1;  // no frame for this long: a stall
  double reconnect_period_s = 0.2;
};

struct ForwarderCounts {
  std::uint64_t records = 0;    // every record read from the source
  std::uint64_t forwarded = 0;  // datagrams sent
  std::uint64_t malformed = 0;  // records that are not a struct can_frame
  std::uint64_t unknown_id = 0;
  std::uint64_t wrong_length = 0;
  std::uint64_t not_data = 0;
  std::uint64_t dropped_flood = 0;
  std::uint64_t stalls = 0;
  std::uint64_t reconnects = 0;
  std::uint64_t send_errors = 0;
  std::uint64_t offset_resets = 0;
};

class ForceForwarder {
 public:
  // Throws LinkError when the UDP destination cannot be resolved or the socket not made.
  ForceForwarder(std::unique_ptr<CanSource> source, AmplifierConfig amplifiers, ForwarderConfig config);
  ~ForceForwarder();
  ForceForwarder(const ForceForwarder&) = delete;
  ForceForwarder& operator=(const ForceForwarder&) = delete;

  // Runs until `stop` turns true. An offset reset is requested by setting `reset_offsets`
  // (a signal handler may do so) or by a control datagram from the destination.
  void run(const std::atomic<bool>& stop, std::atomic<bool>& reset_offsets);

  const ForwarderCounts& counts() const { return counts_; }
  // The counts as one JSON object (aramis-forced prints it on exit).
  std::string summaryJson() const;

 private:
  struct Bucket {
    double tokens = 0.0;
    double last_s = 0.0;
  };
  void drainSource(double now);
  void handleFrame(const can_frame& frame, double now);
  void handleControl();
  void checkStall(double now);
  void tryReconnect(double now);
  bool admit(int instrument, double now);
  void applyReset(const char* why);

  std::unique_ptr<CanSource> source_;
  AmplifierDecoder decoder_;
  ForwarderConfig config_;
  UniqueFd udp_;
  ForwarderCounts counts_;
  std::vector<Bucket> buckets_;  // per instrument number (index = instrument)
  std::vector<std::uint8_t> packet_;
  std::uint32_t seq_ = 0;
  double last_frame_s_ = 0.0;
  double last_reconnect_s_ = 0.0;
  double flood_logged_s_ = -1e9;
  bool stalled_ = false;
  bool source_open_ = true;
};

}  // namespace aramis::hal
