#include "aramis/hal/force_datagram.hpp"

#include <bit>
#include <cstring>

namespace aramis::hal {

namespace {

static_assert(std::endian::native == std::endian::little, "the wire format is little-endian; add byte swaps");

template <class T>
void put(std::vector<std::uint8_t>& out, T value) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.insert(out.end(), bytes, bytes + sizeof(T));
}

template <class T>
T get(std::span<const std::uint8_t> bytes, std::size_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

}  // namespace

void encodeForceDatagram(std::uint32_t seq, double t_s, std::span<const ForceDatagramEntry> entries,
                         std::vector<std::uint8_t>& out) {
  out.clear();
  put(out, kForceDatagramMagic);
  put(out, seq);
  put(out, t_s);
  put(out, static_cast<std::uint16_t>(entries.size()));
  for (const ForceDatagramEntry& e : entries) {
    put(out, e.instrument);
    put(out, e.fx);
    put(out, e.fy);
    put(out, e.fz);
  }
}

std::optional<ForceDatagram> decodeForceDatagram(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < kForceDatagramHeaderBytes || get<std::uint32_t>(bytes, 0) != kForceDatagramMagic)
    return std::nullopt;
  const auto count = get<std::uint16_t>(bytes, 16);
  if (bytes.size() != kForceDatagramHeaderBytes + count * kForceDatagramEntryBytes) return std::nullopt;
  ForceDatagram d;
  d.seq = get<std::uint32_t>(bytes, 4);
  d.t_s = get<double>(bytes, 8);
  d.entries.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t o = kForceDatagramHeaderBytes + i * kForceDatagramEntryBytes;
    d.entries[i] = {get<std::uint16_t>(bytes, o), get<float>(bytes, o + 2), get<float>(bytes, o + 6),
                    get<float>(bytes, o + 10)};
  }
  return d;
}

std::vector<std::uint8_t> encodeForceControl(std::uint32_t command) {
  std::vector<std::uint8_t> out;
  put(out, kForceControlMagic);
  put(out, command);
  return out;
}

std::optional<std::uint32_t> decodeForceControl(std::span<const std::uint8_t> bytes) {
  if (bytes.size() != 8 || get<std::uint32_t>(bytes, 0) != kForceControlMagic) return std::nullopt;
  return get<std::uint32_t>(bytes, 4);
}

}  // namespace aramis::hal
