#pragma once
// Positions and extents of the model files in mm, within 10 m of the basis origin (docs/formats/setup.md,
// docs/formats/scene.md). Shared by the set-up and scene loaders.
#include <cmath>
#include <string>

#include "aramis/kinematics/frame.hpp"
#include "aramis/model/json_reader.hpp"

namespace aramis::model {

inline constexpr double kRoomMm = 1e4;

// The three numbers of `key`, each within +-kRoomMm (else the reader's error naming the key).
inline kinematics::Vector3 roomPoint(const JsonReader& j, const std::string& key) {
  const auto v = j.numbers<3>(key);
  for (double x : v)
    if (!(std::abs(x) <= kRoomMm)) j.child(key).fail("coordinates must lie within +-10000 mm");
  return {v[0], v[1], v[2]};
}

}  // namespace aramis::model
