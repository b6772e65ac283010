// aramis-cli keyframes (formats.md 5): a key-frame program interpolated, checked (IK, joint and tip speed
// limits, collisions of all tracks) and written as a format-1 trajectory at the robot cycle.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <string>

#include "aramis/io/trajectory_csv.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/trajectory/plan_checker.hpp"
#include "cli.hpp"

namespace aramis::cli {

namespace {

io::Recording toRecording(const traj::PlanCheck& check) {
  io::Recording rec;
  for (const traj::TrackSamples& t : check.tracks) {
    if (!t.planned) continue;
    std::vector<io::TrajectorySample>& rows = rec.tracks[t.track];
    rows.reserve(t.poses.size());
    for (const traj::PoseSample& p : t.poses) {
      io::TrajectorySample s;
      s.t = p.t;
      s.position = p.position_mm;
      s.orientation = p.orientation;
      s.grip = p.grip;
      rows.push_back(s);
    }
  }
  return rec;
}

int runKeyframes(const Args& args) {
  const std::string in = args.require("in");
  const std::string out = args.require("out");
  const traj::KeyFrameProgram program = traj::loadKeyFrames(in);
  const SetUp setup = SetUp::loadNamed(args.get("setup").value_or("default"));
  const traj::PlanningConfig config = traj::PlanningConfig::loadNamed(args.get("planning").value_or("default"));
  const double cycle_ms = args.number("cycle-ms", 0.0);
  if (args.get("cycle-ms") && !(cycle_ms > 0.0)) throw UsageError("--cycle-ms must be positive");
  traj::PlanChecker checker(setup, config);
  const traj::PlanCheck check = checker.check(program, cycle_ms / 1000.0);
  if (!check.ok()) {
    const std::vector<std::string> problems = check.problems();
    for (const std::string& p : problems) std::cerr << "aramis-cli: " << p << "\n";
    std::printf("%s\n", nlohmann::json({{"ok", false}, {"reason", problems.front()}}).dump().c_str());
    return kExitUnsafe;
  }
  io::writeTrajectoryCsv(out, toRecording(check));
  nlohmann::ordered_json summary;
  summary["ok"] = true;
  summary["duration"] = check.duration();
  summary["samples"] = check.times.size();
  summary["segments"] = check.segments.size();
  summary["tracks"] = program.plans.size();
  summary["cycle_ms"] = check.cycle_s * 1000.0;
  std::printf("%s\n", summary.dump().c_str());
  return kExitOk;
}

}  // namespace

Command keyframesCommand() {
  return {"keyframes",
          "interpolate and check a key-frame plan, write its trajectory",
          "usage: aramis-cli keyframes --in KF.json --out TRAJ.csv [--setup NAME|FILE] [--cycle-ms C]\n"
          "                            [--planning NAME|FILE]\n\n"
          "KF.json (formats.md 5, docs/formats/keyframes.md): {\"track\":1,\"interpolation\":\"spline\"|\"linear\",\n"
          "\"mode\":\"nonstop\"|\"stop\",\"keyframes\":[{\"t\":0,\"pose\":[x,y,z,qw,qx,qy,qz],\"grip\":0},...]}, or\n"
          "{\"plans\":[...]} for several tracks. Poses are the tip frame V in the basis frame (mm, unit quaternion).\n"
          "The plan is interpolated (docs/trajectory.md), sampled every C ms (default: the robot cycle,\n"
          "controller.cycle_ms of the robot description; C may only be shorter), and every sample is checked:\n"
          "trocar and robot IK within the joint limits, the joint speed limits (joints[].max_speed) and the tip\n"
          "speed limit of the planning settings (models/planning/default.json), collisions of all tracks (tracks\n"
          "without a plan stay at their home posture). TRAJ.csv is format 1 (formats.md 1) at that cycle.\n"
          "stdout: {\"ok\":true,\"duration\":S,\"samples\":N,\"segments\":K,\"tracks\":T,\"cycle_ms\":C}, or\n"
          "{\"ok\":false,\"reason\":\"...\"} with exit 4 when a segment is unreachable, collides or is too fast: the\n"
          "reason names the track, the segment (key-frame i..i+1) and what to change (for a speed limit the time\n"
          "the segment needs more); nothing is written then. Exit 2 on malformed input (file and key named).\n",
          {"in", "out", "setup", "cycle-ms", "planning"},
          {},
          runKeyframes};
}

}  // namespace aramis::cli
