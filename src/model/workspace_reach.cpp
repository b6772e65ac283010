#include "aramis/model/workspace_reach.hpp"

namespace aramis::model {

WorkspaceReach measureReach(const Track& track, const kinematics::WorkspaceSpec& spec, int samples,
                            std::uint64_t seed) {
  const kinematics::ArmKinematics arm = track.kinematics();
  kinematics::WorkspaceSampler sampler(spec, track.port_mm, seed);
  const kinematics::ArmJoints home{track.home, {}};
  WorkspaceReach r;
  for (; r.samples < samples; ++r.samples) {
    const kinematics::ArmSolution s = arm.solve(sampler.next(track.instrument.has_wrist), home);
    if (s.ok) {
      ++r.solved;
    } else if (r.first_failure.empty()) {
      r.first_failure = s.message;
    }
  }
  return r;
}

}  // namespace aramis::model
