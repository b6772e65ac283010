#include "aramis/hal/kernel_driver_phantom.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>

#include <cerrno>
#include <cmath>

#include "aramis/hal/robot.hpp"

namespace aramis::hal {

KernelDriverPhantom::KernelDriverPhantom(KernelPhantomConfig config)
    : config_(std::move(config)), kinematics_(config_.geometry) {}

KernelDriverPhantom::~KernelDriverPhantom() { close(); }

void KernelDriverPhantom::open() {
  close();
  UniqueFd fd(::open(config_.device.c_str(), O_RDWR | O_CLOEXEC));
  if (!fd.valid())
    throw LinkError(config_.name + ": cannot open the PHANToM kernel driver device " + config_.device + ": " +
                    errnoText(errno) + " (load the ported phnpci driver; docs/protocols/phantom.md)");
  PhnEncoders e{};
  if (::ioctl(fd.get(), kPhnIocGetEncoders, &e) < 0)
    throw LinkError(config_.name + ": " + config_.device + " does not answer the encoder ioctl (" + errnoText(errno) +
                    "): not the ported PHANToM driver of docs/protocols/phantom.md");
  fd_ = std::move(fd);
  frame_ = 0;
  t0_ = monotonicSeconds();
}

void KernelDriverPhantom::close() noexcept {
  if (!fd_.valid()) return;
  PhnForces off = motorValues(kinematics::Vector3::Zero(), config_.calibration, false);
  if (::ioctl(fd_.get(), kPhnIocSetForces, &off) < 0)
    logLine("phantom", config_.name + ": could not zero the motors on close: " + errnoText(errno));
  fd_.reset();
}

kinematics::PhantomEncoders KernelDriverPhantom::anglesFromCounts(const PhnEncoders& e,
                                                                  const KernelPhantomCalibration& c) {
  kinematics::PhantomEncoders q;
  for (int i = 0; i < 6; ++i) {
    const auto k = static_cast<std::size_t>(i);
    q[i] = c.counts_per_rad[k] != 0.0 ? (e.count[k] - c.zero_counts[k]) / c.counts_per_rad[k] : 0.0;
  }
  return q;
}

PhnForces KernelDriverPhantom::motorValues(const kinematics::Vector3& sigma, const KernelPhantomCalibration& c,
                                           bool enable) {
  PhnForces f{};
  for (int i = 0; i < 3; ++i) {
    const double v = std::round(sigma[i] * c.dac_per_sigma[static_cast<std::size_t>(i)]);
    const double limit = c.dac_limit;
    f.dac[i] = static_cast<std::int32_t>(std::isfinite(v) ? std::clamp(v, -limit, limit) : 0.0);
  }
  f.enable = enable ? 1U : 0U;
  return f;
}

PhnEncoders KernelDriverPhantom::readEncoders() {
  PhnEncoders e{};
  if (::ioctl(fd_.get(), kPhnIocGetEncoders, &e) < 0)
    throw LinkError(config_.name + ": encoder ioctl on " + config_.device + " failed: " + errnoText(errno));
  return e;
}

StylusState KernelDriverPhantom::servoFrame(const kinematics::Vector3& force_N) {
  if (!fd_.valid()) throw LinkError(config_.name + ": servoFrame on a closed device");
  const PhnEncoders e = readEncoders();
  const kinematics::PhantomEncoders q = anglesFromCounts(e, config_.calibration);
  StylusState s;
  s.frame = ++frame_;
  s.t_s = monotonicSeconds() - t0_;
  s.joints_rad = q.head<3>();
  s.pose = kinematics_.stylusPose(q);
  s.button = (e.buttons & 1U) != 0U;
  s.in_inkwell = (e.buttons & 2U) != 0U;
  const kinematics::ServoTorques servo = kinematics_.servoTorques(force_N, s.joints_rad);
  PhnForces out = motorValues(servo.on() ? servo.sigma : kinematics::Vector3::Zero(), config_.calibration, servo.on());
  if (::ioctl(fd_.get(), kPhnIocSetForces, &out) < 0)
    throw LinkError(config_.name + ": force ioctl on " + config_.device + " failed: " + errnoText(errno));
  return s;
}

}  // namespace aramis::hal
