// aramis-cli keyframes (docs/formats/keyframes.md): a key-frame program interpolated, checked (IK, joint and tip speed
// limits, collisions of all tracks) and written as a format-1 trajectory at the robot cycle.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <thread>

#include "aramis/control/launcher.hpp"
#include "aramis/io/csv.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/storage/store.hpp"
#include "aramis/trajectory/plan_checker.hpp"
#include "aramis/trajectory/trajectory_executor.hpp"
#include "cli.hpp"
#include "robot_execution.hpp"

namespace aramis::cli {

namespace {

io::Recording toRecording(const trajectory::PlanCheck& check) {
  io::Recording rec;
  for (const trajectory::TrackSamples& t : check.tracks) {
    if (!t.planned) continue;
    std::vector<io::TrajectorySample>& rows = rec.tracks[t.track];
    rows.reserve(t.poses.size());
    for (const trajectory::PoseSample& p : t.poses) {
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

// Store errors about the request (URL, unknown plan id, a name the store refuses) are bad input (exit 2).
[[noreturn]] void rethrowStoreError(const storage::StoreError& e) {
  using K = storage::StoreError::Kind;
  if (e.kind() == K::kBadUrl || e.kind() == K::kNotFound || e.kind() == K::kBadInput) throw UsageError(e.what());
  throw;
}

std::unique_ptr<storage::Store> openPlanStore(const Args& args) {
  const auto url = args.get("db");
  if (!url) {
    if (args.get("save") || args.get("from-db")) throw UsageError("--save and --from-db need --db URL (docs/cli.md)");
    return nullptr;
  }
  try {
    return storage::openStore(*url);
  } catch (const storage::StoreError& e) {
    rethrowStoreError(e);
  }
}

// The program from --in KF.json or from the store (--from-db ID).
trajectory::KeyFrameProgram loadProgram(const Args& args, storage::Store* db) {
  const auto id = args.get("from-db");
  if (args.get("in") && id) throw UsageError("give either --in or --from-db, not both");
  if (!id) return trajectory::loadKeyFrames(args.require("in"));
  const long long number = args.integer("from-db", 0, 1, std::numeric_limits<storage::Id>::max());
  try {
    const storage::KeyFramePlanRecord rec = db->loadKeyframePlan(static_cast<storage::Id>(number));
    return trajectory::parseKeyFrames(rec.json, "db key-frame plan " + *id + " ('" + rec.name + "')");
  } catch (const storage::StoreError& e) {
    rethrowStoreError(e);
  }
}

int runKeyframes(const Args& args) {
  if (const auto where = args.get("execute")) simulatedExecution(*where, "--execute");
  // Opened first (an unwritable --out fails before any work) and committed last: a refused plan or a failed
  // execution leaves no file.
  io::AtomicFile out(args.require("out"));
  const std::unique_ptr<storage::Store> db = openPlanStore(args);
  const trajectory::KeyFrameProgram program = loadProgram(args, db.get());
  const model::SetUp setup = model::SetUp::loadNamed(args.get("setup").value_or("default"));
  const trajectory::PlanningConfig config =
      trajectory::PlanningConfig::loadNamed(args.get("planning").value_or("default"));
  // 0.1 ms: far below any controller's cycle, and a bound on the samples a checked plan may need.
  const double cycle_ms = args.numberIn("cycle-ms", 0.0, 0.1, 1000.0);
  trajectory::PlanChecker checker(setup, config);
  const trajectory::PlanCheck check = checker.check(program, cycle_ms / 1000.0);
  if (!check.ok()) {
    const std::vector<std::string> problems = check.problems();
    for (const std::string& p : problems) std::cerr << "aramis-cli: " << p << "\n";
    std::printf("%s\n", nlohmann::json({{"ok", false}, {"reason", problems.front()}}).dump().c_str());
    return kExitUnsafe;
  }
  if (!io::writeTrajectoryCsv(out.handle(), toRecording(check)))
    throw io::OutputError(args.require("out") + ": write failed");
  storage::Id saved = 0;
  if (const auto name = args.get("save")) {
    // One record per program; track 0 marks a program of several tracks (the "plans" form).
    const int track = program.plans.size() == 1 ? program.plans.front().track : 0;
    try {
      saved = db->saveKeyframePlan(*name, track, trajectory::keyFramesJson(program));
    } catch (const storage::StoreError& e) {
      rethrowStoreError(e);
    }
  }
  nlohmann::ordered_json summary;
  summary["ok"] = true;
  summary["duration"] = check.duration();
  summary["samples"] = check.times.size();
  summary["segments"] = check.segments.size();
  summary["tracks"] = program.plans.size();
  summary["cycle_ms"] = check.cycle_s * 1000.0;
  if (saved != 0) summary["plan_id"] = saved;
  int exit_code = kExitOk;
  if (const auto where = args.get("execute")) {
    try {
      summary["executed"] = executeOnRobots(setup, check, *where == "sim", exit_code);
    } catch (const control::LaunchError& e) {
      std::cerr << "aramis-cli: " << e.what() << "\n";
      return kExitLinkLost;
    }
  }
  if (exit_code == kExitOk) out.commit();
  std::printf("%s\n", summary.dump().c_str());
  return exit_code;
}

}  // namespace

Command keyframesCommand() {
  return {"keyframes",
          "interpolate and check a key-frame plan, write its trajectory",
          "usage: aramis-cli keyframes --in KF.json|--from-db ID --out TRAJ.csv [--setup NAME|FILE] [--cycle-ms C]\n"
          "                            [--planning NAME|FILE] [--db URL [--save NAME]] [--execute sim|setup]\n\n"
          "KF.json (docs/formats/keyframes.md): {\"track\":1,\"interpolation\":\"spline\"|\"linear\",\n"
          "\"mode\":\"nonstop\"|\"stop\",\"keyframes\":[{\"t\":0,\"pose\":[x,y,z,qw,qx,qy,qz],\"grip\":0},...]}, or\n"
          "{\"plans\":[...]} for several tracks. Poses are the tip frame V in the basis frame (mm, unit quaternion).\n"
          "The plan is interpolated (docs/trajectory.md), sampled every C ms (default: the robot cycle,\n"
          "controller.cycle_ms of the robot description; C may only be shorter), and every sample is checked:\n"
          "trocar and robot IK within the joint limits, the joint speed limits (joints[].max_speed) and the tip\n"
          "speed limit of the planning settings (models/planning/default.json), collisions of all tracks (tracks\n"
          "without a plan stay at their home posture). TRAJ.csv is format 1 at that cycle.\n"
          "stdout: {\"ok\":true,\"duration\":S,\"samples\":N,\"segments\":K,\"tracks\":T,\"cycle_ms\":C}, or\n"
          "{\"ok\":false,\"reason\":\"...\"} with exit 4 when a segment is unreachable, collides or is too fast: the\n"
          "reason names the track, the segment (key-frame i..i+1) and what to change (for a speed limit the time\n"
          "the segment needs more); nothing is written then. Exit 2 on malformed input (file and key named).\n"
          "--db URL (sqlite:PATH or mysql://...) with --save NAME stores the program in the database\n"
          "when it passes (the summary then has \"plan_id\"); --from-db ID plans a stored program instead of --in.\n"
          "--execute sim|setup: after the checks pass, streams the joint trajectory in real time through the\n"
          "ControlUnit, with sim to one aramis-simrobot per track (started at the plan's first set-point), with setup\n"
          "to exactly the robots the set-up file's links name (real controllers, simulators only where it says so;\n"
          "docs/formats/setup.md), and adds \"executed\":{\"cycles\":N,\"final_error_deg\":E}. Exit 5, before any\n"
          "robot moved, when a robot cannot be connected or stands elsewhere than the plan's first set-point (the\n"
          "message names the track and its set-up key), and when a robot stops answering or is stopped.\n",
          {"in", "out", "setup", "cycle-ms", "planning", "db", "save", "from-db", "execute"},
          {},
          runKeyframes};
}

}  // namespace aramis::cli
