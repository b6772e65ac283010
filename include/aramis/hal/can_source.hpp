#pragma once
// Where aramis-forced reads CAN frames from (docs/protocols/force.md):
//   socketcan:IFACE   a SocketCAN raw socket bound to the interface (a real bus, vcan)
//   seqpacket:PATH    a Unix SOCK_SEQPACKET socket at PATH carrying raw `struct can_frame`
//                     records, one per packet, as a raw CAN socket does (tests, tunnels)
#include <linux/can.h>

#include <memory>
#include <string>

#include "aramis/hal/posix_io.hpp"

namespace aramis::hal {

enum class CanRead : std::uint8_t {
  Frame,       // `frame` holds one classic CAN frame
  Malformed,   // a record of the wrong size (not a struct can_frame); ignored
  WouldBlock,  // nothing to read now
  Closed,      // the peer closed or the interface failed: reopen()
};

class CanSource {
 public:
  virtual ~CanSource() = default;
  CanSource() = default;
  CanSource(const CanSource&) = delete;
  CanSource& operator=(const CanSource&) = delete;

  // The spec it was made from, for log lines.
  virtual std::string describe() const = 0;
  // Pollable descriptor (-1 while closed).
  virtual int fd() const = 0;
  // Non-blocking read of one record.
  virtual CanRead read(can_frame& frame) = 0;
  // (Re)opens the source; false (with `error` set) when it cannot be opened now.
  virtual bool reopen(std::string& error) = 0;
};

// Parses the spec and opens the source. Throws std::invalid_argument for a malformed
// spec and LinkError (naming the interface or path and the cause) when it cannot be opened.
std::unique_ptr<CanSource> openCanSource(const std::string& spec);

}  // namespace aramis::hal
