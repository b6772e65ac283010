// What the teleoperation tests share: the session rate and the default set-up, loaded once.
#pragma once

#include "aramis/model/setup.hpp"

namespace aramis::test {

// The session's cycle rate in these tests (the PHANToM rate of the default links).
inline constexpr double kRate = 1000.0;

inline const model::SetUp& defaultSetup() {
  static const model::SetUp s = model::SetUp::loadNamed("default");
  return s;
}

}  // namespace aramis::test
