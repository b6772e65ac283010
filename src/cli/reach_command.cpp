// aramis-cli reach: how much of the required surgical workspace (docs/kinematics.md "The default set-up":
// tips within 60 mm of the situs centre, jaw axis within 40 deg of the port
// line) a set-up reaches with full trocar + robot IK, per track.
#include <cstdio>

#include "aramis/model/workspace_reach.hpp"
#include "cli.hpp"

namespace aramis::cli {

namespace {

int runReach(const Args& args) {
  const model::SetUp setup = model::SetUp::loadNamed(args.get("setup").value_or("default"));
  const double samples = args.number("samples", 10000);
  if (samples < 1 || samples > 1e7) throw UsageError("--samples must be between 1 and 10000000");
  const kinematics::WorkspaceSpec spec{setup.situs_center_mm, args.numberIn("radius", 60.0, 0.1, 1000.0),
                                       kinematics::deg2rad(args.numberIn("cone-deg", 40.0, 0.0, 180.0))};
  std::printf("{\"setup\":\"%s\",\"tracks\":[", setup.name.c_str());
  bool all = true;
  for (std::size_t i = 0; i < setup.tracks.size(); ++i) {
    const model::Track& t = setup.tracks[i];
    const model::WorkspaceReach r =
        model::measureReach(t, spec, static_cast<int>(samples), 1000 + static_cast<std::uint64_t>(t.id));
    all = all && r.complete();
    std::printf("%s{\"track\":%d,\"name\":\"%s\",\"samples\":%d,\"solved\":%d}", i ? "," : "", t.id, t.name.c_str(),
                r.samples, r.solved);
  }
  std::printf("],\"complete\":%s}\n", all ? "true" : "false");
  return all ? kExitOk : kExitUnsafe;
}

}  // namespace

Command reachCommand() {
  return {"reach",
          "check that a set-up reaches the required surgical workspace",
          "usage: aramis-cli reach [--setup NAME|FILE] [--samples N] [--radius MM] [--cone-deg DEG]\n\n"
          "Samples tip poses within RADIUS (60) mm of the situs centre whose jaw axis lies within CONE (40) deg\n"
          "of the line from the track's port (the camera track looks along that line), solves trocar and\n"
          "robot IK for each and prints {\"tracks\":[{\"track\":1,\"samples\":N,\"solved\":K},...],\"complete\":B}.\n"
          "Exit 0 when every sample is solved, 4 otherwise.\n",
          {"setup", "samples", "radius", "cone-deg"},
          {},
          runReach};
}

}  // namespace aramis::cli
