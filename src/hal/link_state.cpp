#include "aramis/hal/robot.hpp"

namespace aramis::hal {

const char* toString(LinkState s) {
  switch (s) {
    case LinkState::Disconnected: return "disconnected";
    case LinkState::Connected: return "connected";
    case LinkState::RealTime: return "real-time";
    case LinkState::Fault: return "fault";
  }
  return "unknown";
}

}  // namespace aramis::hal
