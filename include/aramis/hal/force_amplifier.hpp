#pragma once
// Strain-gauge amplifier frames on the CAN bus (thesis 2.6, 3.3.5;
// docs/protocols/force.md): decoding and calibration.
//
// Frame layout (default set-up): instrument k (1..3) sends measurements with the
// standard 11-bit CAN ID 0x600 + 0x10*k and exactly 8 data bytes: four channels
// x, y, z, spare of uint16 raw values, high byte first. A channel's calibrated value is
//   f = (raw - 32768) / 32768 * full_scale_n - offset_n.
// Defaults: full scale 10 N per channel, offset 0. IDs, full scales and offsets come
// from an amplifier file (schema "aramis.amplifiers/1", docs/formats/amplifiers.md).
// The offset reset (the pedal of thesis 3.3.5) makes the current readings the zero.
//
// Threading: one thread (the acquisition loop) calls decode() and resetOffsets().
#include <linux/can.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace aramis::hal {

struct AmplifierChannelSet {
  int instrument = 1;                              // 1..3 (the tracks of docs/formats/trajectory.md)
  std::uint32_t can_id = 0x610;                    // standard 11-bit identifier of the measurement frames
  std::array<double, 3> full_scale_n{10, 10, 10};  // x, y, z
  std::array<double, 3> offset_n{0, 0, 0};         // subtracted after scaling
};

struct AmplifierConfig {
  std::vector<AmplifierChannelSet> instruments;

  // Instruments 1..3 with the IDs of docs/protocols/force.md and the default calibration.
  static AmplifierConfig defaults();
  // Throws ConfigError naming the file and key (unknown instrument, duplicate ID, ID above 0x7FF, ...).
  static AmplifierConfig load(const std::filesystem::path& file);
};

struct ForceMeasurement {
  int instrument = 0;
  std::array<double, 3> force_n{0, 0, 0};  // gauge frame G, offsets applied
};

enum class FrameVerdict : std::uint8_t {
  Measurement,  // decoded
  UnknownId,    // a standard data frame whose ID belongs to no configured instrument
  WrongLength,  // a configured ID with a DLC other than 8
  NotData,      // remote, error or extended-format frame
};

struct DecoderCounts {
  std::uint64_t measurements = 0;
  std::uint64_t unknown_id = 0;
  std::uint64_t wrong_length = 0;
  std::uint64_t not_data = 0;
};

class AmplifierDecoder {
 public:
  explicit AmplifierDecoder(AmplifierConfig config);

  // Classifies a frame and, for a measurement, writes the calibrated force to `out`.
  FrameVerdict decode(const can_frame& frame, ForceMeasurement& out);
  // Offsets := the latest uncorrected reading of every instrument that has sent one.
  // Returns how many instruments were reset.
  int resetOffsets();

  const DecoderCounts& counts() const { return counts_; }
  const AmplifierConfig& config() const { return config_; }

  // The uncorrected value of one raw channel: (raw - 32768) / 32768 * full_scale.
  static double scale(std::uint16_t raw, double full_scale_n);

 private:
  AmplifierConfig config_;
  std::vector<std::optional<std::array<double, 3>>> last_raw_force_;  // per configured instrument, before offsets
  DecoderCounts counts_;
};

}  // namespace aramis::hal
