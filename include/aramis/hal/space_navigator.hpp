#pragma once
// A 3D mouse (3Dconnexion SpaceNavigator and kin) through spacenavd's own protocol on its AF_UNIX stream socket
// (docs/protocols/spacenav.md): the daemon sends every client fixed 32-byte events, eight native 32-bit ints:
//   [0] type: 0 motion, 1 button press, 2 button release (others skipped)
//   motion: [1..3] translation x, y, z, [4..6] rotation rx, ry, rz (device units), [7] ms since the last motion
//   button: [1] the button number
// The client sends nothing (protocol version 0, the daemon's default).
//
// Use: open() (non-blocking; false with a reason when spacenavd is not there), then poll(stylus, elapsed) from the
// thread that owns the pad (a QTimer): it reads every pending event without blocking and drives the HandStylus.
//   - Motion is velocity control: the latest motion event is the puck's deflection d (per axis, |d| <= dead_band
//     counts as 0); each poll moves the stylus by  translation_axes * d_xyz * mm_per_unit_s * elapsed_s  and turns
//     it by the rotation vector  rotation_axes * d_rxyz * rad_per_unit_s * elapsed_s  (frame P). A deflection holds
//     until the next motion event (spacenavd sends all zeros when the puck is let go).
//   - Button 0 press / release is the stylus button; other buttons are counted only.
// A disconnect (the daemon ends, EOF or a read error) zeroes the deflection, releases a stylus button this device
// pressed, and makes connected() false with fault() saying why; open() may be called again. Bytes of a partial
// event are kept until the rest arrives. Not thread-safe: one thread calls every method.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "aramis/hal/hand_stylus.hpp"
#include "aramis/hal/posix_io.hpp"

namespace aramis::hal {

inline constexpr const char* kSpacenavSocket = "/var/run/spnav.sock";

struct SpaceNavigatorConfig {
  std::string socket_path = kSpacenavSocket;
  double mm_per_unit_s = 0.2;     // translation: mm/s per device unit (full deflection, about 350 units: 70 mm/s)
  double rad_per_unit_s = 0.002;  // rotation: rad/s per device unit (350 units: 0.7 rad/s, 40 deg/s)
  int dead_band = 15;             // |value| <= dead_band is taken as 0 (the puck never rests at exactly 0)
  // Device axes (spacenavd: x right, y up, z away from the user, as its configuration leaves them) to frame P,
  // the master pad's axes (the user faces +x_P, z_P up, the right is -y_P): x_P = device z, y_P = -device x,
  // z_P = device y. The rotation axes map alike; flip a sign here (or in spnavrc) where a device turns the other way.
  Eigen::Matrix3d translation_axes = (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, 1, 0).finished();
  Eigen::Matrix3d rotation_axes = (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, 1, 0).finished();
};

struct SpaceNavigatorEvent {
  int type = 0;  // 0 motion, 1 press, 2 release
  std::array<int, 7> data{};
};
inline constexpr std::size_t kSpacenavEventBytes = 32;
inline constexpr double kSpacenavMaxStep_s = 0.1;
// Decodes one 32-byte event (native byte order, as the daemon writes it).
SpaceNavigatorEvent decodeSpacenavEvent(const unsigned char* bytes);

class SpaceNavigator {
 public:
  explicit SpaceNavigator(SpaceNavigatorConfig config = {});

  // Connects to the daemon's socket; false (fault() says why: no socket, refused, permission) if it cannot.
  // Never throws for an absent daemon.
  bool open();
  void close() noexcept;
  bool connected() const { return fd_.valid(); }
  const std::string& fault() const { return fault_; }

  // Reads every pending event (non-blocking) and moves `stylus` for `elapsed_s` seconds (clamped to
  // kSpacenavMaxStep_s, so a stalled caller never jumps) at the deflection of the latest motion event.
  // Returns the number of complete events taken. Without a connection: 0, nothing moves.
  int poll(HandStylus& stylus, double elapsed_s);

  // The current deflection (after the dead band): tx, ty, tz, rx, ry, rz in device units.
  const std::array<int, 6>& deflection() const { return deflection_; }
  bool button(int index) const { return index >= 0 && index < 32 && ((buttons_ >> index) & 1U) != 0; }
  std::uint64_t events() const { return events_; }
  std::uint64_t skipped() const { return skipped_; }  // events of another type
  const SpaceNavigatorConfig& config() const { return config_; }

 private:
  bool readPending();  // false: the connection ended
  void take(const SpaceNavigatorEvent& e, HandStylus& stylus);
  void lost(std::string why, HandStylus& stylus);  // by value: `why` may be fault_ itself
  void drive(HandStylus& stylus, double elapsed_s) const;

  SpaceNavigatorConfig config_;
  UniqueFd fd_;
  std::string fault_;
  std::string buffer_;  // bytes read and not yet taken (a partial event waits here for its rest)
  std::array<int, 6> deflection_{};
  std::uint32_t buttons_ = 0;
  bool pressed_stylus_ = false;
  std::uint64_t events_ = 0;
  std::uint64_t skipped_ = 0;
};

}  // namespace aramis::hal
