#pragma once
// The serial line protocol between the control computer and the server on the Kuka
// controller (thesis 3.1.1). The original protocol is not public: this one is the
// project's own, *assumed*, documented in docs/protocols/kuka.md. In short:
//   frame   '$' BODY '*' HH "\r\n", HH = XOR of the BODY bytes as two upper-case hex digits
//   body    space-separated tokens, at most kMaxBody bytes; joints A1..A6 in degrees, 4 decimals
// Bytes outside a frame, over-long frames and bad checksums are dropped and counted.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aramis/kinematics/dh_chain.hpp"
#include "aramis/model/robot_description.hpp"

namespace aramis::hal::kuka {

inline constexpr std::size_t kMaxBody = 200;

std::string encodeFrame(std::string_view body);
std::uint8_t checksum(std::string_view body);

// Splits a byte stream into frame bodies.
class FrameReader {
 public:
  void feed(const char* data, std::size_t size);
  // The next complete, valid body, if any.
  std::optional<std::string> next();
  std::uint64_t badFrames() const { return bad_; }

 private:
  std::string buffer_;
  std::vector<std::string> ready_;
  std::size_t ready_pos_ = 0;
  bool in_frame_ = false;
  bool noise_ = false;
  std::uint64_t bad_ = 0;
};

std::vector<std::string> tokens(std::string_view body);
// "A1 .. A6" in degrees with 4 decimals, from joints in radians.
std::string jointsToken(const kinematics::Joints& q_rad);
// Six degree tokens starting at `first` -> radians; empty on a malformed number.
std::optional<kinematics::Joints> parseJoints(const std::vector<std::string>& t, std::size_t first);

// Index of the first joint outside the robot's limits (or non-finite), -1 if none.
int firstJointOutsideLimits(const model::RobotDescription& robot, const kinematics::Joints& q);
// "A2 = 36.0 deg outside [-155, 35] deg" for that joint.
std::string describeLimitViolation(const model::RobotDescription& robot, const kinematics::Joints& q, int joint);

}  // namespace aramis::hal::kuka
