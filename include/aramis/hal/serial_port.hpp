#pragma once
// A serial line in raw mode, 8 data bits, no parity, 1 stop bit, no flow control
// (termios), non-blocking. Works the same on a real UART and on a pseudo-terminal.
#include <chrono>
#include <string>

#include "aramis/hal/posix_io.hpp"

namespace aramis::hal {

class SerialPort {
 public:
  // Throws LinkError naming the device on failure; std::invalid_argument for an unsupported baud rate.
  SerialPort(const std::string& device, int baud);

  const std::string& device() const { return device_; }
  int fd() const { return fd_.get(); }
  // Writes all bytes or throws LinkError (waits at most `timeout` for a full output buffer).
  void writeAll(const std::string& bytes, std::chrono::milliseconds timeout);
  // Reads what is available (non-blocking) into `out` (appends); returns false on a hang-up or error.
  bool readAvailable(std::string& out);
  // Drops unread input and unsent output.
  void flush();

  static bool supportedBaud(int baud);
  // Raw 8N1 settings on any terminal descriptor (also used for the simulator's pty).
  static void makeRaw(int fd, int baud, const std::string& what);

 private:
  std::string device_;
  UniqueFd fd_;
};

}  // namespace aramis::hal
