#include "aramis/hal/melfa/mxt_packet.hpp"

#include <bit>

namespace aramis::hal::mxt {

namespace {

void put16(Bytes& b, std::size_t off, std::uint16_t v) {
  b[off] = static_cast<std::uint8_t>(v & 0xFFU);
  b[off + 1] = static_cast<std::uint8_t>(v >> 8U);
}

void put32(Bytes& b, std::size_t off, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) b[off + i] = static_cast<std::uint8_t>((v >> (8U * i)) & 0xFFU);
}

std::uint16_t get16(std::span<const std::uint8_t> b, std::size_t off) {
  return static_cast<std::uint16_t>(b[off] | (b[off + 1] << 8U));
}

std::uint32_t get32(std::span<const std::uint8_t> b, std::size_t off) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(b[off + i]) << (8U * i);
  return v;
}

void putData(Bytes& b, std::size_t off, const Data& d) {
  for (std::size_t i = 0; i < kDataWords; ++i) put32(b, off + 4 * i, d[i]);
}

Data getData(std::span<const std::uint8_t> b, std::size_t off) {
  Data d{};
  for (std::size_t i = 0; i < kDataWords; ++i) d[i] = get32(b, off + 4 * i);
  return d;
}

}  // namespace

JointValues jointsOf(const Data& data) {
  JointValues j{};
  for (std::size_t i = 0; i < kJointSlots; ++i) j[i] = std::bit_cast<float>(data[i]);
  return j;
}

Data jointData(const JointValues& joints) {
  Data d{};
  for (std::size_t i = 0; i < kJointSlots; ++i) d[i] = std::bit_cast<std::uint32_t>(joints[i]);
  return d;
}

Bytes encode(const Packet& p) {
  Bytes b{};
  put16(b, kOffCommand, p.command);
  put16(b, kOffSendType, p.send_type);
  put16(b, kOffRecvType, p.recv_type);
  put16(b, 6, p.reserve);
  putData(b, kOffData, p.data);
  put16(b, kOffSendIoType, p.send_io_type);
  put16(b, kOffRecvIoType, p.recv_io_type);
  put16(b, kOffBitTop, p.bit_top);
  put16(b, kOffBitMask, p.bit_mask);
  put16(b, kOffIoData, p.io_data);
  put16(b, kOffTCount, p.tcount);
  put32(b, kOffCCount, p.ccount);
  for (std::size_t k = 0; k < kMonitorBlocks; ++k) {
    put16(b, kOffMonitor[k], p.monitor[k].type);
    put16(b, kOffMonitor[k] + 2, 0);
    putData(b, kOffMonitor[k] + 4, p.monitor[k].data);
  }
  return b;
}

std::optional<Packet> decode(std::span<const std::uint8_t> b) {
  if (b.size() != kPacketSize) return std::nullopt;
  Packet p;
  p.command = get16(b, kOffCommand);
  p.send_type = get16(b, kOffSendType);
  p.recv_type = get16(b, kOffRecvType);
  p.reserve = get16(b, 6);
  p.data = getData(b, kOffData);
  p.send_io_type = get16(b, kOffSendIoType);
  p.recv_io_type = get16(b, kOffRecvIoType);
  p.bit_top = get16(b, kOffBitTop);
  p.bit_mask = get16(b, kOffBitMask);
  p.io_data = get16(b, kOffIoData);
  p.tcount = get16(b, kOffTCount);
  p.ccount = get32(b, kOffCCount);
  for (std::size_t k = 0; k < kMonitorBlocks; ++k) {
    p.monitor[k].type = get16(b, kOffMonitor[k]);
    p.monitor[k].data = getData(b, kOffMonitor[k] + 4);
  }
  return p;
}

}  // namespace aramis::hal::mxt
