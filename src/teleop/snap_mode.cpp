#include "aramis/teleop/snap_mode.hpp"

#include <algorithm>
#include <stdexcept>

namespace aramis::teleop {

const char* toString(SnapState s) {
  switch (s) {
    case SnapState::Disconnected: return "disconnected";
    case SnapState::Engaged: return "engaged";
    case SnapState::Declutched: return "declutched";
    case SnapState::Returning: return "returning";
    case SnapState::Aligning: return "aligning";
  }
  return "unknown";
}

SnapMode::SnapMode(std::vector<int> tracks, int first, const SnapParams& params)
    : tracks_(std::move(tracks)), params_(params) {
  const auto it = std::find(tracks_.begin(), tracks_.end(), first);
  if (tracks_.empty() || it == tracks_.end())
    throw std::invalid_argument("snap mode: track " + std::to_string(first) + " is not among the master's tracks");
  index_ = static_cast<std::size_t>(it - tracks_.begin());
  if (!(params.align_threshold_rad > 0.0)) throw std::invalid_argument("snap mode: threshold must be positive");
  if (!(params.align_speed_rad_s >= 0.0)) throw std::invalid_argument("snap mode: align speed must not be negative");
}

void SnapMode::connect() {
  if (state_ == SnapState::Disconnected) state_ = SnapState::Engaged;
}

void SnapMode::disconnect() { state_ = SnapState::Disconnected; }

void SnapMode::selectNext() {
  index_ = (index_ + 1) % tracks_.size();
  state_ = SnapState::Returning;
}

void SnapMode::update(const SnapPedals& pedals, bool at_initial_posture, double orientation_error_rad) {
  const bool press = pedals.clutch && !clutch_was_pressed_;
  const bool snap = pedals.snap && !snap_was_pressed_;
  clutch_was_pressed_ = pedals.clutch;
  snap_was_pressed_ = pedals.snap;
  just_engaged_ = false;
  last_error_ = orientation_error_rad;
  switch (state_) {
    case SnapState::Disconnected: break;
    case SnapState::Engaged:
      if (snap)
        selectNext();
      else if (press)
        state_ = SnapState::Declutched;
      break;
    case SnapState::Declutched:
      if (press || snap) selectNext();
      break;
    case SnapState::Returning:
      if (at_initial_posture) state_ = SnapState::Aligning;
      break;
    case SnapState::Aligning:
      if (orientation_error_rad < params_.align_threshold_rad) {
        state_ = SnapState::Engaged;
        just_engaged_ = true;
      }
      break;
  }
}

}  // namespace aramis::teleop
