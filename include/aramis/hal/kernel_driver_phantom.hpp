#pragma once
// The PHANToM behind the ported kernel driver of thesis A.6 (phnpci, 64-bit Linux):
// encoders are read and motor values written with ioctl() on a character device.
// The driver's interface is not published; the layout below is *assumed* and spelled
// out in docs/protocols/phantom.md, which also lists what a site must provide.
#include <linux/ioctl.h>

#include <array>
#include <cstdint>
#include <string>

#include "aramis/hal/phantom_device.hpp"
#include "aramis/hal/posix_io.hpp"
#include "aramis/kinematics/phantom.hpp"

namespace aramis::hal {

// Assumed ioctl interface of the ported driver (fixed-width types: thesis A.6 replaced
// int/long by u32 for the 64-bit port).
struct PhnEncoders {
  std::int32_t count[6];  // q1, q2, q3 arm servos, q4, q5, q6 gimbal
  std::uint32_t buttons;  // bit 0 stylus switch, bit 1 stylus in the inkwell
  std::uint32_t status;   // bit 0 amplifiers enabled, bit 1 over-temperature (motors cut by the card)
};
struct PhnForces {
  std::int32_t dac[3];   // motor values of servos 1..3, signed, |dac| <= dac_limit
  std::uint32_t enable;  // 1 amplifiers on, 0 off
};
static_assert(sizeof(PhnEncoders) == 32 && sizeof(PhnForces) == 16, "the assumed driver ABI");
inline constexpr unsigned kPhnIocMagic = 'P';
inline constexpr unsigned long kPhnIocGetEncoders = _IOR(kPhnIocMagic, 0x01, PhnEncoders);
inline constexpr unsigned long kPhnIocSetForces = _IOW(kPhnIocMagic, 0x02, PhnForces);

struct KernelPhantomCalibration {
  std::array<double, 6> counts_per_rad{};  // encoder counts per radian (sign = direction)
  std::array<double, 6> zero_counts{};     // counts at q = 0 (read in the inkwell, A.5 calibration position)
  std::array<double, 3> dac_per_sigma{};   // motor value for sigma = 1 (1 N at the elbow, spring-scale calibrated)
  std::int32_t dac_limit = 2047;           // the card's motor value range
};

struct KernelPhantomConfig {
  std::string name = "phantom-right";
  std::string device = "/dev/phantom0";
  kinematics::PhantomGeometry geometry;
  KernelPhantomCalibration calibration;
};

class KernelDriverPhantom final : public PhantomDevice {
 public:
  explicit KernelDriverPhantom(KernelPhantomConfig config);
  ~KernelDriverPhantom() override;

  std::string name() const override { return config_.name; }
  // Throws LinkError naming the device path: absent node, no permission, or a node that
  // does not answer the encoder ioctl (not the ported driver).
  void open() override;
  void close() noexcept override;
  StylusState servoFrame(const kinematics::Vector3& force_N) override;
  double peakForceN() const override { return config_.geometry.max_force_n; }

  // The mapping from encoder counts to joint angles and from servo factors to motor values.
  static kinematics::PhantomEncoders anglesFromCounts(const PhnEncoders& e, const KernelPhantomCalibration& c);
  static PhnForces motorValues(const kinematics::Vector3& sigma, const KernelPhantomCalibration& c, bool enable);

 private:
  PhnEncoders readEncoders();
  KernelPhantomConfig config_;
  kinematics::PhantomKinematics kinematics_;
  UniqueFd fd_;
  std::uint64_t frame_ = 0;
  double t0_ = 0.0;
};

}  // namespace aramis::hal
