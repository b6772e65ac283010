#pragma once
// Foot pedals of the master console (thesis 2.7, 3.4.1, 3.4.2). Pedals are named
// (docs/formats/console-script.md): startstop, clutch, offset, estop, plus any a set-up defines.
#include <string>
#include <vector>

namespace aramis::hal {

inline constexpr const char* kPedalStartStop = "startstop";
inline constexpr const char* kPedalClutch = "clutch";
inline constexpr const char* kPedalOffset = "offset";
inline constexpr const char* kPedalEmergencyStop = "estop";
// Snap mode (thesis 3.4.2): switch the master to the next manipulator (the master pad's N key; a set-up may name it).
inline constexpr const char* kPedalSnap = "snap";
inline constexpr const char* kPedalSkill = "skill";

class FootPedals {
 public:
  virtual ~FootPedals() = default;
  FootPedals() = default;
  FootPedals(const FootPedals&) = delete;
  FootPedals& operator=(const FootPedals&) = delete;

  virtual std::vector<std::string> names() const = 0;
  // Current state; an unknown pedal name throws std::out_of_range naming it.
  virtual bool pressed(const std::string& pedal) const = 0;
};

}  // namespace aramis::hal
