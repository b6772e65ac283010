#include "aramis/hal/kuka/kuka_protocol.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "aramis/io/csv.hpp"

namespace aramis::hal::kuka {

namespace {
constexpr char kHex[] = "0123456789ABCDEF";
int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

std::uint8_t checksum(std::string_view body) {
  std::uint8_t x = 0;
  for (char c : body) x = static_cast<std::uint8_t>(x ^ static_cast<std::uint8_t>(c));
  return x;
}

std::string encodeFrame(std::string_view body) {
  const std::uint8_t cs = checksum(body);
  std::string f;
  f.reserve(body.size() + 6);
  f += '$';
  f += body;
  f += '*';
  f += kHex[cs >> 4U];
  f += kHex[cs & 0xFU];
  f += "\r\n";
  return f;
}

void FrameReader::feed(const char* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    const char c = data[i];
    if (c == '$') {
      if (in_frame_) ++bad_;  // a frame cut short by the next one
      in_frame_ = true;
      noise_ = false;
      buffer_.clear();
      continue;
    }
    if (!in_frame_) {
      if (c != '\r' && c != '\n' && !noise_) {
        ++bad_;  // one count per run of noise between frames
        noise_ = true;
      }
      continue;
    }
    if (c == '\n') {
      in_frame_ = false;
      std::string& b = buffer_;
      if (!b.empty() && b.back() == '\r') b.pop_back();
      const auto star = b.rfind('*');
      if (star == std::string::npos || star + 3 != b.size()) {
        ++bad_;
        continue;
      }
      const int hi = hexValue(b[star + 1]), lo = hexValue(b[star + 2]);
      const std::string body = b.substr(0, star);
      if (hi < 0 || lo < 0 || checksum(body) != static_cast<std::uint8_t>(hi * 16 + lo)) {
        ++bad_;
        continue;
      }
      ready_.push_back(body);
      continue;
    }
    if (buffer_.size() >= kMaxBody + 4) {
      ++bad_;
      in_frame_ = false;
      continue;
    }
    buffer_ += c;
  }
}

std::optional<std::string> FrameReader::next() {
  if (ready_pos_ >= ready_.size()) {
    ready_.clear();
    ready_pos_ = 0;
    return std::nullopt;
  }
  return std::move(ready_[ready_pos_++]);
}

std::vector<std::string> tokens(std::string_view body) {
  std::vector<std::string> out;
  std::stringstream in{std::string(body)};
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

std::string jointsToken(const kinematics::Joints& q_rad) {
  std::string out;
  char buffer[32];
  for (int i = 0; i < kinematics::kRobotDof; ++i) {
    std::snprintf(buffer, sizeof buffer, "%s%.4f", i ? " " : "", kinematics::rad2deg(q_rad[i]));
    out += buffer;
  }
  return out;
}

std::optional<kinematics::Joints> parseJoints(const std::vector<std::string>& t, std::size_t first) {
  if (t.size() < first + kinematics::kRobotDof) return std::nullopt;
  kinematics::Joints q;
  for (int i = 0; i < kinematics::kRobotDof; ++i) {
    double deg = 0.0;
    if (!io::parseFinite(t[first + static_cast<std::size_t>(i)], deg)) return std::nullopt;
    q[i] = kinematics::deg2rad(deg);
  }
  return q;
}

int firstJointOutsideLimits(const model::RobotDescription& robot, const kinematics::Joints& q) {
  for (int i = 0; i < kinematics::kRobotDof; ++i)
    if (!std::isfinite(q[i]) || !robot.chain.limits(i).contains(q[i], 1e-9)) return i;
  return -1;
}

std::string describeLimitViolation(const model::RobotDescription& robot, const kinematics::Joints& q, int joint) {
  const kinematics::JointLimits& l = robot.chain.limits(joint);
  char text[160];
  std::snprintf(text, sizeof text, "%s = %.4f deg outside [%.4g, %.4g] deg", robot.joint_names[joint].c_str(),
                kinematics::rad2deg(q[joint]), kinematics::rad2deg(l.min_rad), kinematics::rad2deg(l.max_rad));
  return text;
}

}  // namespace aramis::hal::kuka
