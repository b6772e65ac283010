#include "aramis/hal/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>

#include "aramis/hal/robot.hpp"

namespace aramis::hal {

namespace {

speed_t speedOf(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: throw std::invalid_argument("unsupported baud rate " + std::to_string(baud));
  }
}

}  // namespace

bool SerialPort::supportedBaud(int baud) {
  try {
    speedOf(baud);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

void SerialPort::makeRaw(int fd, int baud, const std::string& what) {
  termios t{};
  if (::tcgetattr(fd, &t) < 0) throw LinkError(what + ": not a terminal: " + errnoText(errno));
  ::cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  const speed_t speed = speedOf(baud);
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd, TCSANOW, &t) < 0) throw LinkError(what + ": cannot set 8N1 raw mode: " + errnoText(errno));
}

SerialPort::SerialPort(const std::string& device, int baud) : device_(device) {
  speedOf(baud);  // reject a bad rate before touching the device
  fd_.reset(::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (!fd_.valid()) throw LinkError("serial line " + device + ": cannot open: " + errnoText(errno));
  makeRaw(fd_.get(), baud, "serial line " + device);
  flush();
}

void SerialPort::writeAll(const std::string& bytes, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_.get(), bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR)
      throw LinkError("serial line " + device_ + ": write failed: " + errnoText(errno));
    if (std::chrono::steady_clock::now() >= deadline)
      throw LinkError("serial line " + device_ + ": output blocked for " + std::to_string(timeout.count()) + " ms");
    pollfd p{fd_.get(), POLLOUT, 0};
    ::poll(&p, 1, 1);
  }
}

bool SerialPort::readAvailable(std::string& out) {
  char buffer[512];
  for (;;) {
    const ssize_t n = ::read(fd_.get(), buffer, sizeof buffer);
    if (n > 0) {
      out.append(buffer, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return true;
    return n == 0;  // 0: nothing there (raw tty, VMIN=0); -1 (EIO): the other side hung up
  }
}

void SerialPort::flush() { ::tcflush(fd_.get(), TCIOFLUSH); }

}  // namespace aramis::hal
