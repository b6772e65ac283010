#pragma once
// How much of the required surgical workspace (docs/kinematics.md "The default set-up"; WorkspaceSpec) one
// track of a set-up reaches with full trocar + robot IK. Used by
// `aramis-cli reach` and tools/setup-reach.
#include <cstdint>
#include <string>

#include "aramis/kinematics/workspace_sampler.hpp"
#include "aramis/model/setup.hpp"

namespace aramis::model {

struct WorkspaceReach {
  int samples = 0;
  int solved = 0;
  std::string first_failure;  // the message of the first pose not solved
  bool complete() const { return solved == samples; }
};

// Samples tip poses (the camera, without a wrist, looks along the port line)
// and solves each from the track's home posture.
WorkspaceReach measureReach(const Track& track, const kinematics::WorkspaceSpec& spec, int samples, std::uint64_t seed);

}  // namespace aramis::model
