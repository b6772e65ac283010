#pragma once
// The MELFA real-time external control packet ("MXT", docs/protocols/melfa.md): 196 bytes,
// little-endian, exchanged over UDP once per controller cycle. Encoded and decoded
// byte by byte at the offsets of docs/protocols/melfa.md, never through a struct's memory
// layout, so the wire format does not depend on the compiler or on sizeof(long).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace aramis::hal::mxt {

inline constexpr std::size_t kPacketSize = 196;
inline constexpr std::size_t kDataWords = 10;  // the 40-byte data union as 32-bit words
inline constexpr std::size_t kMonitorBlocks = 3;
inline constexpr std::size_t kJointSlots = 8;  // JOINT: 8 float32, rad (6 used by a six-axis robot)

// Offsets of docs/protocols/melfa.md.
inline constexpr std::size_t kOffCommand = 0, kOffSendType = 2, kOffRecvType = 4, kOffData = 8, kOffSendIoType = 48,
                             kOffRecvIoType = 50, kOffBitTop = 52, kOffBitMask = 54, kOffIoData = 56, kOffTCount = 58,
                             kOffCCount = 60;
inline constexpr std::array<std::size_t, kMonitorBlocks> kOffMonitor = {64, 108, 152};

enum class Command : std::uint16_t { Null = 0, Move = 1, End = 255 };

// Data type codes (SendType, RecvType, RecvTypeN).
enum class DataType : std::uint16_t {
  None = 0,
  Pose = 1,
  Joint = 2,
  Pulse = 3,
  PoseFiltered = 4,
  JointFiltered = 5,
  PulseFiltered = 6,
  PoseEncoder = 7,
  JointEncoder = 8,
  PulseEncoder = 9,
  CurrentCommand = 10,
  CurrentFeedback = 11,
};

// The 40-byte union: JOINT = words 0..7 as float32; POSE = 8 float32 + 2 uint32 flags; PULSE = 8 int32.
using Data = std::array<std::uint32_t, kDataWords>;
using JointValues = std::array<float, kJointSlots>;

JointValues jointsOf(const Data& data);
Data jointData(const JointValues& joints);

struct MonitorBlock {
  std::uint16_t type = 0;  // a DataType code
  Data data{};
};

struct Packet {
  std::uint16_t command = 0;  // a Command code (kept raw: a decoder must not reject unknown codes silently)
  std::uint16_t send_type = 0;
  std::uint16_t recv_type = 0;
  std::uint16_t reserve = 0;
  Data data{};
  std::uint16_t send_io_type = 0;  // 0 none, 1 out, 2 in
  std::uint16_t recv_io_type = 0;
  std::uint16_t bit_top = 0;
  std::uint16_t bit_mask = 0;
  std::uint16_t io_data = 0;
  std::uint16_t tcount = 0;  // controller cycles without communication (MXTTOUT != -1)
  std::uint32_t ccount = 0;  // communication counter, incremented by the client each cycle
  std::array<MonitorBlock, kMonitorBlocks> monitor{};
};

using Bytes = std::array<std::uint8_t, kPacketSize>;

Bytes encode(const Packet& packet);
// nullopt unless `bytes` is exactly kPacketSize long.
std::optional<Packet> decode(std::span<const std::uint8_t> bytes);

}  // namespace aramis::hal::mxt
