#include "aramis/hal/force_amplifier.hpp"

#include <cmath>
#include <set>
#include <string>

#include "aramis/model/json_reader.hpp"

namespace aramis::hal {

namespace {

constexpr std::uint32_t kStandardIdMax = 0x7FF;

std::uint32_t readCanId(const model::JsonReader& entry) {
  const model::JsonReader id = entry.child("can_id");
  if (id.raw().is_string()) {
    const std::string text = id.raw().get<std::string>();
    std::size_t used = 0;
    unsigned long value = 0;
    try {
      value = std::stoul(text, &used, 0);  // "0x610" or "1552"
    } catch (const std::exception&) {
      id.fail("not a CAN identifier: '" + text + "'");
    }
    if (used != text.size()) id.fail("not a CAN identifier: '" + text + "'");
    if (value > kStandardIdMax) id.fail("CAN identifier " + text + " is above 0x7FF (11-bit identifiers only)");
    return static_cast<std::uint32_t>(value);
  }
  const double value = id.asNumber();
  if (value < 0 || value > kStandardIdMax || value != static_cast<double>(static_cast<std::uint32_t>(value)))
    id.fail("CAN identifier must be an integer 0..0x7FF");
  return static_cast<std::uint32_t>(value);
}

std::array<double, 3> readTriple(const model::JsonReader& entry, const std::string& key, double fallback) {
  if (!entry.has(key)) return {fallback, fallback, fallback};
  const model::JsonReader node = entry.child(key);
  if (node.raw().is_number()) {
    const double v = node.raw().get<double>();
    return {v, v, v};
  }
  return entry.numbers<3>(key);
}

}  // namespace

AmplifierConfig AmplifierConfig::defaults() {
  AmplifierConfig config;
  for (int k = 1; k <= 3; ++k) {
    AmplifierChannelSet set;
    set.instrument = k;
    set.can_id = 0x600U + 0x10U * static_cast<std::uint32_t>(k);
    config.instruments.push_back(set);
  }
  return config;
}

AmplifierConfig AmplifierConfig::load(const std::filesystem::path& file) {
  const model::JsonReader root = model::JsonReader::fromFile(file);
  root.expectSchema("aramis.amplifiers/1");
  const model::JsonReader list = root.child("instruments");
  if (list.size() == 0) list.fail("at least one instrument is needed");
  AmplifierConfig config;
  std::set<int> instruments;
  std::set<std::uint32_t> ids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const model::JsonReader entry = list.element(i);
    AmplifierChannelSet set;
    const double k = entry.number("instrument");
    if (k < 1 || k > 4 || k != static_cast<double>(static_cast<int>(k)))
      entry.child("instrument").fail("instrument must be an integer 1..4");
    set.instrument = static_cast<int>(k);
    set.can_id = entry.has("can_id") ? readCanId(entry) : 0x600U + 0x10U * static_cast<std::uint32_t>(set.instrument);
    set.full_scale_n = readTriple(entry, "full_scale_n", 10.0);
    set.offset_n = readTriple(entry, "offset_n", 0.0);
    for (double fs : set.full_scale_n)
      if (!(fs > 0.0 && fs <= 1000.0)) entry.child("full_scale_n").fail("full scale must be in (0, 1000] N");
    for (double off : set.offset_n)
      if (!(std::abs(off) <= 1000.0)) entry.child("offset_n").fail("offset must be within -1000 .. 1000 N");
    if (!instruments.insert(set.instrument).second)
      entry.fail("instrument " + std::to_string(set.instrument) + " twice");
    if (!ids.insert(set.can_id).second) entry.fail("CAN identifier used twice");
    config.instruments.push_back(set);
  }
  return config;
}

AmplifierDecoder::AmplifierDecoder(AmplifierConfig config)
    : config_(std::move(config)), last_raw_force_(config_.instruments.size()) {}

double AmplifierDecoder::scale(std::uint16_t raw, double full_scale_n) {
  return (static_cast<double>(raw) - 32768.0) / 32768.0 * full_scale_n;
}

FrameVerdict AmplifierDecoder::decode(const can_frame& frame, ForceMeasurement& out) {
  if ((frame.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0U) {
    ++counts_.not_data;
    return FrameVerdict::NotData;
  }
  const std::uint32_t id = frame.can_id & CAN_SFF_MASK;
  for (std::size_t i = 0; i < config_.instruments.size(); ++i) {
    const AmplifierChannelSet& set = config_.instruments[i];
    if (set.can_id != id) continue;
    if (frame.len != 8) {
      ++counts_.wrong_length;
      return FrameVerdict::WrongLength;
    }
    std::array<double, 3> raw_force{};
    for (std::size_t c = 0; c < 3; ++c) {
      const auto raw = static_cast<std::uint16_t>((frame.data[2 * c] << 8U) | frame.data[2 * c + 1]);
      raw_force[c] = scale(raw, set.full_scale_n[c]);
      out.force_n[c] = raw_force[c] - set.offset_n[c];
    }
    last_raw_force_[i] = raw_force;
    out.instrument = set.instrument;
    ++counts_.measurements;
    return FrameVerdict::Measurement;
  }
  ++counts_.unknown_id;
  return FrameVerdict::UnknownId;
}

int AmplifierDecoder::resetOffsets() {
  int reset = 0;
  for (std::size_t i = 0; i < config_.instruments.size(); ++i) {
    if (!last_raw_force_[i]) continue;
    config_.instruments[i].offset_n = *last_raw_force_[i];
    ++reset;
  }
  return reset;
}

}  // namespace aramis::hal
