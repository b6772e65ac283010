#pragma once
// PHANToM haptic device (thesis 2.5, 3.1.3, A.5, A.6): 6-DoF stylus input, 3-DoF
// force output, servo loop at 1 kHz. Back ends: a simulated device (scripted or
// replayed stylus, recorded forces) and, at a site that has one, the ported
// kernel driver of A.6 or the OpenHaptics HD API behind the same interface.
//
// Threading: the ControlUnit's PHANToM thread calls servoFrame() once per
// servo frame; no other method is called concurrently with it.
#include <cstdint>
#include <string>

#include "aramis/kinematics/frame.hpp"

namespace aramis::hal {

struct StylusState {
  double t_s = 0.0;                                                // device clock
  kinematics::Transform pose = kinematics::Transform::Identity();  // stylus frame in the PHANToM frame P, mm
  kinematics::Vector3 joints_rad = kinematics::Vector3::Zero();    // q1..q3 of the arm (thesis A.5)
  bool button = false;                                             // stylus switch
  bool in_inkwell = false;                                         // resting in its holder (calibration position)
  std::uint64_t frame = 0;
};

class PhantomDevice {
 public:
  virtual ~PhantomDevice() = default;
  PhantomDevice() = default;
  PhantomDevice(const PhantomDevice&) = delete;
  PhantomDevice& operator=(const PhantomDevice&) = delete;

  virtual std::string name() const = 0;  // "phantom-left", "phantom-right"
  virtual void open() = 0;               // throws hal::LinkError
  virtual void close() noexcept = 0;     // forces to zero first
  // One servo frame: applies `force_N` (frame P, already limited by the caller to the
  // device's peak force; the device clamps again) and returns the new stylus state.
  virtual StylusState servoFrame(const kinematics::Vector3& force_N) = 0;
  virtual double peakForceN() const = 0;  // 8.5 N for the Premium 1.5
};

}  // namespace aramis::hal
