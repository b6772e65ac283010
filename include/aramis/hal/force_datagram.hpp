#pragma once
// The forwarded force datagram of docs/protocols/force.md (aramis-forced -> control computer),
// little-endian, packed:
//   u32 magic 0x46465241, u32 seq, f64 t (s, sender clock), u16 count,
//   count x {u16 instrument, f32 fx, f32 fy, f32 fz}   (N, gauge frame G)
// and the control datagram the control computer sends back to the forwarder's address
// (docs/protocols/force.md, this project's own addition):
//   u32 magic 0x43464152 ("RAFC" on the wire), u32 command (1 = reset offsets).
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace aramis::hal {

inline constexpr std::uint32_t kForceDatagramMagic = 0x46465241U;
inline constexpr std::uint32_t kForceControlMagic = 0x43464152U;
inline constexpr std::uint32_t kForceControlResetOffsets = 1U;
inline constexpr std::size_t kForceDatagramHeaderBytes = 18;
inline constexpr std::size_t kForceDatagramEntryBytes = 14;

struct ForceDatagramEntry {
  std::uint16_t instrument = 0;
  float fx = 0, fy = 0, fz = 0;
};

struct ForceDatagram {
  std::uint32_t seq = 0;
  double t_s = 0.0;
  std::vector<ForceDatagramEntry> entries;
};

// Appends the encoding to `out` (cleared first).
void encodeForceDatagram(std::uint32_t seq, double t_s, std::span<const ForceDatagramEntry> entries,
                         std::vector<std::uint8_t>& out);
// Empty on a wrong magic, a truncated packet or trailing bytes.
std::optional<ForceDatagram> decodeForceDatagram(std::span<const std::uint8_t> bytes);

std::vector<std::uint8_t> encodeForceControl(std::uint32_t command);
// The command of a well-formed control datagram.
std::optional<std::uint32_t> decodeForceControl(std::span<const std::uint8_t> bytes);

}  // namespace aramis::hal
