#include "aramis/sim/force_profile.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "aramis/kinematics/frame.hpp"

namespace aramis::sim {

namespace {

std::vector<double> numbersAfterColon(const std::string& spec, std::size_t expected) {
  const auto colon = spec.find(':');
  std::vector<double> values;
  if (colon != std::string::npos) {
    std::stringstream in(spec.substr(colon + 1));
    std::string item;
    while (std::getline(in, item, ',')) {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != item.size() || !std::isfinite(v))
        throw std::invalid_argument(
            std::string("force profile '").append(spec).append("': '").append(item).append("' is not a number"));
      values.push_back(v);
    }
  }
  if (values.size() != expected)
    throw std::invalid_argument("force profile '" + spec + "': expected " + std::to_string(expected) + " numbers");
  return values;
}

}  // namespace

ForceProfile ForceProfile::parse(const std::string& spec) {
  ForceProfile p;
  p.spec_ = spec;
  const std::string kind = spec.substr(0, spec.find(':'));
  std::vector<double> v;
  if (kind == "constant") {
    p.kind_ = Kind::Constant;
    v = numbersAfterColon(spec, 3);
  } else if (kind == "sine") {
    p.kind_ = Kind::Sine;
    v = numbersAfterColon(spec, 2);
  } else if (kind == "step") {
    p.kind_ = Kind::Step;
    v = numbersAfterColon(spec, 4);
  } else {
    throw std::invalid_argument("force profile '" + spec + "': unknown kind (constant:, sine:, step:)");
  }
  for (std::size_t i = 0; i < v.size(); ++i) p.p_[i] = v[i];
  return p;
}

std::array<double, 3> ForceProfile::at(double t_s, int instrument) const {
  switch (kind_) {
    case Kind::Constant: return {p_[0], p_[1], p_[2]};
    case Kind::Sine: {
      const double w = 2.0 * kinematics::kPi * p_[1];
      const double phase = instrument * kinematics::kPi / 4.0;
      return {p_[0] * std::sin(w * t_s + phase), p_[0] * std::cos(w * t_s + phase),
              0.5 * p_[0] * std::sin(2.0 * w * t_s + phase)};
    }
    case Kind::Step:
      if (t_s < p_[0]) return {0, 0, 0};
      return {p_[1], p_[2], p_[3]};
  }
  return {0, 0, 0};
}

std::uint16_t rawFromForce(double force_n, double full_scale_n) {
  const double raw = std::round(force_n / full_scale_n * 32768.0) + 32768.0;
  return static_cast<std::uint16_t>(std::clamp(raw, 0.0, 65535.0));
}

can_frame measurementFrame(const hal::AmplifierChannelSet& set, const std::array<double, 3>& force_n) {
  can_frame frame{};
  frame.can_id = set.can_id;
  frame.len = 8;
  for (std::size_t c = 0; c < 4; ++c) {
    const std::uint16_t raw = c < 3 ? rawFromForce(force_n[c], set.full_scale_n[c]) : std::uint16_t{32768};
    frame.data[2 * c] = static_cast<std::uint8_t>(raw >> 8U);
    frame.data[2 * c + 1] = static_cast<std::uint8_t>(raw & 0xFFU);
  }
  return frame;
}

}  // namespace aramis::sim
