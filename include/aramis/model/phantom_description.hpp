#pragma once
// A PHANToM type as data (models/phantoms/*.json, schema "aramis.phantom/1"):
//   {"schema": "aramis.phantom/1", "name": "premium15",
//    "lengths_mm": {"l1": 209.55, "l2": 169.545, "l3": 31.75},
//    "joints": [{"name": "q1", "min": -90, "max": 90}, ...3 entries, deg],
//    "upside_down": true, "max_force_n": 8.5, "singularity_radius_mm": 50,
//    "servo_rate_hz": 1000 (optional)}
// "vendor", "model" and "comment" are free text and ignored here.
#include <filesystem>

#include "aramis/kinematics/phantom.hpp"

namespace aramis::model {

// Throws ConfigError naming the file and the key when a value is missing or wrong.
// Usage: loadPhantomGeometry(resolveModel("phantoms", "premium15")).
kinematics::PhantomGeometry loadPhantomGeometry(const std::filesystem::path& file);

}  // namespace aramis::model
