// The wire formats: R3 replies and requests, MXT real-time packets, force datagrams, KUKA frames, CAN frames of
// the strain-gauge amplifiers, and the store URL. Every decoder returns "no value" on a bad input, never crashes.
#include <linux/can.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "aramis/hal/force_amplifier.hpp"
#include "aramis/hal/force_datagram.hpp"
#include "aramis/hal/kuka/kuka_protocol.hpp"
#include "aramis/hal/melfa/mxt_packet.hpp"
#include "aramis/hal/melfa/r3_protocol.hpp"
#include "aramis/storage/store_error.hpp"
#include "aramis/storage/store_url.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const std::string text = aramis::fuzz::text(data, size);
  (void)aramis::hal::r3::parseReply(text);
  (void)aramis::hal::r3::parseRequest(text);
  (void)aramis::hal::mxt::decode(bytes);
  (void)aramis::hal::decodeForceDatagram(bytes);
  (void)aramis::hal::decodeForceControl(bytes);
  aramis::hal::kuka::FrameReader frames;
  frames.feed(text.data(), text.size());
  while (const auto body = frames.next()) (void)aramis::hal::kuka::parseJoints(aramis::hal::kuka::tokens(*body), 1);
  can_frame frame{};
  frame.can_id = size > 0 ? data[0] : 0;
  frame.can_dlc = static_cast<std::uint8_t>(size > 1 ? data[1] : 0);
  std::memcpy(frame.data, data + std::min<std::size_t>(size, 2), std::min<std::size_t>(size > 2 ? size - 2 : 0, 8));
  aramis::hal::AmplifierDecoder decoder(aramis::hal::AmplifierConfig::defaults());
  aramis::hal::ForceMeasurement m;
  (void)decoder.decode(frame, m);
  try {
    (void)aramis::storage::StoreUrl::parse(text);
  } catch (const aramis::storage::StoreError&) {
  }
  return 0;
}
