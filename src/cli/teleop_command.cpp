// aramis-cli teleop (docs/formats/console-script.md): plays a master-console script through the
// same TeleopSession the GUI runs, against the set-up's robots, and writes what
// the instruments did in format 1.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "aramis/control/launcher.hpp"
#include "aramis/control/teleop_link.hpp"
#include "aramis/io/csv.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/model/json_reader.hpp"
#include "aramis/storage/recorder.hpp"
#include "aramis/study/study_design.hpp"
#include "aramis/teleop/script_player.hpp"
#include "cli.hpp"

namespace aramis::cli {

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

teleop::ConsoleScript loadScript(const std::string& file) {
  try {
    return teleop::ConsoleScript::read(file);
  } catch (const io::CsvError& e) {
    throw UsageError(e.what());
  }
}

// One recorded sample per track and session cycle (thesis 3.4.1): pose, joints, grip, pedals, activity.
storage::SampleRow sampleOf(const teleop::TrackCommand& tc, const teleop::TeleopOutput& out, double t0) {
  storage::SampleRow row;
  row.t = out.t_s - t0;
  const kinematics::Vector3& p = tc.basis_T_tip.translation();
  const kinematics::Quaternion q(tc.basis_T_tip.linear());
  const double pose[7] = {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
  std::copy(std::begin(pose), std::end(pose), std::begin(row.pose));
  row.has_joints = true;
  for (int j = 0; j < kinematics::kRobotDof; ++j) row.joints[j] = tc.joints.robot[j];
  row.grip = tc.grip;
  row.switches = (tc.driven ? 1U : 0U) | (out.flags.collision_blocked ? 2U : 0U) | (out.flags.estop ? 4U : 0U);
  row.activity = out.activity;
  return row;
}

struct Recording {
  std::unique_ptr<storage::Recorder> recorder;
  double t0 = 0.0;
  void push(const teleop::TeleopOutput& out) {
    if (out.t_s < t0 - 1e-9) return;  // the move into the situs is not part of the recording
    for (std::size_t i = 0; i < out.tracks.size(); ++i)
      if (out.tracks[i].present) recorder->producer(static_cast<int>(i) + 1).push(sampleOf(out.tracks[i], out, t0));
  }
};

// One run of a study's schedule (docs/study.md "Study files"): --study FILE --seed N --run K recomputes the
// schedule and takes its K-th run; the condition's program keys are merged into the program file, and the
// recorded session is tagged with the study, subject, task, condition and repetition.
using study::StudyRun;

std::optional<StudyRun> studyRun(const Args& args) {
  if (!args.get("study")) {
    if (args.get("run") || args.get("seed")) throw UsageError("--run and --seed belong to --study");
    return std::nullopt;
  }
  const study::StudyDesign design = study::loadStudy(args.require("study"));
  const auto seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, std::numeric_limits<long long>::max()));
  const std::vector<study::ScheduledRun> runs = study::schedule(design, seed);
  if (!args.get("run")) throw UsageError("--study needs --run K (1 .. " + std::to_string(runs.size()) + ")");
  const long long k = args.integer("run", 0, 1, static_cast<long long>(runs.size()));
  return study::studyRun(design, seed, runs[static_cast<std::size_t>(k - 1)]);
}

// The program file, with a study condition's keys merged in (RFC 7386 merge patch) where there is one.
teleop::Program loadProgram(const Args& args, const std::optional<StudyRun>& run) {
  const std::string name = args.get("program").value_or("two-arms-manual");
  if (!run) return teleop::Program::loadNamed(name);
  return teleop::Program::loadNamedWithPatch(
      name, run->program_patch, "the keys of condition '" + run->run.condition + "' (" + args.require("study") + ")");
}

std::unique_ptr<storage::Recorder> startRecorder(const Args& args, const model::SetUp& setup,
                                                 const teleop::Program& program, const std::string& script,
                                                 const std::optional<StudyRun>& run) {
  storage::RecorderConfig config;
  config.url = *args.get("db");
  const std::string fallback = run ? run->sessionName() : std::filesystem::path(script).stem().string();
  config.session.name = args.get("name").value_or(fallback);
  if (run) config.session.tags_json = run->tags.dump();
  config.session.setup = setup.name;
  config.session.program = program.name;
  config.session.operator_name = "aramis-cli teleop";
  config.tracks.clear();
  for (const model::Track& t : setup.tracks) config.tracks.push_back(t.id);
  return std::make_unique<storage::Recorder>(config, storage::Recorder::Connector{}, [](const std::string& line) {
    std::fprintf(stderr, "%s\n", line.c_str());
  });
}

// The joints of every track in the session's first (retracted) posture: where the simulators start.
void printSummary(const teleop::PlayReport& r, const std::string& program) {
  const std::size_t rows = r.run.rowCount();
  std::printf(
      "{\"ok\":true,\"program\":\"%s\",\"rows\":%zu,\"cycles\":%zu,\"auto_connected\":%s,\"final_phase\":\"%s\","
      "\"collision_blocked_cycles\":%zu,\"unreachable_cycles\":%zu,\"estop_at\":",
      program.c_str(), rows, r.cycles, r.auto_connected ? "true" : "false", teleop::toString(r.final_phase),
      r.collision_blocked_cycles, r.unreachable_cycles);
  if (r.estop_at_s >= 0.0) {
    std::printf("%.6f", r.estop_at_s);
  } else {
    std::printf("null");
  }
  std::printf(",\"step_us\":{\"p50\":%.2f,\"p99\":%.2f}", percentile(r.step_us, 0.5), percentile(r.step_us, 0.99));
}

void printPostures(const char* key, const std::map<int, kinematics::Joints>& postures) {
  std::printf(",\"%s\":{", key);
  bool first = true;
  for (const auto& [track, q] : postures) {
    std::printf("%s\"%d\":[", first ? "" : ",", track);
    for (int j = 0; j < kinematics::kRobotDof; ++j) std::printf("%s%.9g", j ? "," : "", kinematics::rad2deg(q[j]));
    std::printf("]");
    first = false;
  }
  std::printf("}");
}

// Where the robots started (the session's retracted postures), where they ended (measured) and how many ticks
// their threads ran.
void printRobots(const std::map<int, kinematics::Joints>& start, control::TeleopLink* link) {
  if (!link || !link->robots()) return;
  std::map<int, kinematics::Joints> end;
  std::uint64_t ticks = 0;
  for (const auto& [track, q] : start) {
    const control::RobotSample r = link->unit().robot(track);
    for (int j = 0; j < kinematics::kRobotDof; ++j) end[track][j] = r.measured[static_cast<std::size_t>(j)];
    ticks += r.ticks;
  }
  printPostures("start_deg", start);
  printPostures("final_deg", end);
  std::printf(",\"robot_ticks\":%llu", static_cast<unsigned long long>(ticks));
}

void printRecording(const storage::Recorder* recorder) {
  if (recorder) {
    const storage::RecorderCounters c = recorder->counters();
    std::printf(",\"recording\":{\"session\":%lld,\"generated\":%lld,\"stored\":%lld,\"lost\":%lld}",
                static_cast<long long>(recorder->session()), static_cast<long long>(c.generated),
                static_cast<long long>(c.stored), static_cast<long long>(c.lost));
  }
  std::printf("}\n");
}

int runTeleop(const Args& args) {
  const teleop::ConsoleScript script = loadScript(args.require("script"));
  const model::SetUp setup = model::SetUp::loadNamed(args.get("setup").value_or("default"));
  const std::optional<StudyRun> run = studyRun(args);
  const teleop::Program program = loadProgram(args, run);
  teleop::PlayOptions options;
  options.output_rate_hz = args.number("rate", options.output_rate_hz);
  if (!(options.output_rate_hz > 0.0 && options.output_rate_hz <= options.session_rate_hz))
    throw UsageError("--rate must lie in (0, 1000] Hz");
  const std::string out = args.require("out");
  const std::string robots = args.get("robots").value_or("sim");
  if (robots != "sim" && robots != "model" && robots != "setup")
    throw UsageError("--robots must be sim, setup or model");
  const bool on_robots = robots != "model";
  const bool forces = args.flag("measure-forces") || program.options.measure_forces;
  // --db: with the simulated robots the unit's robot threads record every tick (what the robots did); with
  // --robots model the session thread records every cycle (what was commanded).
  Recording recording;
  std::unique_ptr<storage::Recorder> unit_recorder;
  if (args.get("db")) {
    auto recorder = startRecorder(args, setup, program, args.require("script"), run);
    if (on_robots) {
      unit_recorder = std::move(recorder);
    } else {
      recording.recorder = std::move(recorder);
      recording.t0 = script.start_s();
    }
  }
  teleop::PlayReport report;
  std::unique_ptr<control::TeleopLink> link;
  std::map<int, kinematics::Joints> start;
  try {
    teleop::TeleopSession session(setup, program, options.session_rate_hz);
    if (args.flag("force-feedback")) session.setForceFeedback(true);
    if (on_robots || forces) {
      control::TeleopLinkOptions lo;
      lo.initial = start = session.startPostures();
      lo.robots = on_robots;
      lo.simulated = robots != "setup";
      lo.forces = forces;
      lo.force_profile = args.get("force-profile").value_or("");
      lo.recorder = std::move(unit_recorder);
      link = std::make_unique<control::TeleopLink>(setup, std::move(lo));
      link->sampleRun(script.start_s(), 1.0 / options.output_rate_hz);
      options.realtime = true;
      if (forces) options.before_step = [&link](teleop::ConsoleInput& in) { link->takeForces(in); };
    }
    const teleop::CycleSink sink = [&](const teleop::TeleopOutput& o) {
      const teleop::TeleopOutput& done = link ? link->command(o) : o;
      if (recording.recorder) recording.push(done);
    };
    report = teleop::playScript(session, script, options, sink);
    if (link) link->stop();
  } catch (const std::invalid_argument& e) {
    throw UsageError(args.require("script") + ": " + e.what());
  } catch (const control::LaunchError& e) {
    std::fprintf(stderr, "aramis-cli: %s\n", e.what());
    return kExitLinkLost;
  } catch (const hal::LinkError& e) {
    std::fprintf(stderr, "aramis-cli: %s\n", e.what());
    return kExitLinkLost;
  }
  if (recording.recorder) recording.recorder->stop();
  if (link && link->linkLost()) {
    std::fprintf(stderr, "aramis-cli: robots stopped: %s\n", link->stopReason().c_str());
    return kExitLinkLost;
  }
  io::writeTrajectoryCsv(out, link && link->robots() ? link->run() : report.run);
  printSummary(report, program.name);
  printRobots(start, link.get());
  printRecording(link && link->recorder() ? link->recorder() : recording.recorder.get());
  return kExitOk;
}

}  // namespace

Command teleopCommand() {
  return {
      "teleop",
      "play a master-console script against the set-up's robots (docs/formats/console-script.md)",
      "usage: aramis-cli teleop --script SCRIPT.csv --setup SETUP --out RUN.csv [--program NAME|FILE]\n"
      "                         [--rate HZ] [--db URL [--name NAME]] [--robots sim|setup|model]\n"
      "                         [--measure-forces [--force-profile SPEC]] [--force-feedback]\n"
      "                         [--study STUDY.json --run K [--seed N]]\n\n"
      "SCRIPT.csv: t,device,x,y,z,qw,qx,qy,qz,button with device phantom-left, phantom-right or\n"
      "pedal-NAME, and activity rows (the current-activity number in button); stylus poses in the PHANToM frame P "
      "(mm).\nThe instruments move into the situs before\n"
      "the script's first row; the masters connect on the startstop pedal (at the first row when the\n"
      "script never presses it). The stylus button closes the driven instrument's gripper. Default\n"
      "program: two-arms-manual (phantom-right -> track 1, phantom-left -> track 2).\n"
      "RUN.csv: format 1, every track of the set-up, at --rate (1000) Hz in the script's time base.\n"
      "--db URL records every session cycle of every track (pose, joints, grip, switches, activity) to the\n"
      "store as session NAME (default: the script's file name), through the real-time recorder.\n"
      "stdout: {\"ok\":true,\"rows\":N,\"cycles\":C,...,\"step_us\":{\"p50\":..,\"p99\":..}[,\"recording\":{..}]}.\n"
      "--measure-forces (or the program's measure_forces) starts the set-up's force chain (simulated\n"
      "amplifier, aramis-forced, UDP) and feeds its forces to the session; --force-profile SPEC sets the\n"
      "simulated contact force (aramis-simamp --profile); --force-feedback switches feedback on.\n"
      "--study: run K of the study's schedule for seed N (aramis-cli study schedule): the condition's program keys\n"
      "are merged into the program, and with --db the session is tagged with study, seed, run, subject, task,\n"
      "condition and repetition (docs/study.md).\n"
      "--robots sim (default): every robot simulated (aramis-simrobot, started at the session's retracted\n"
      "posture); setup: exactly the robots the set-up file's links name (docs/formats/setup.md), each of which\n"
      "must stand at the retracted posture; model: the session's commands only, no robot.\n"
      "Exit 5, before any robot moved, when a robot cannot be connected or stands elsewhere (the message names\n"
      "the track and its set-up key), and when a robot stops answering or is stopped.\n"
      "Every address, port and rate comes from the set-up's link settings.\n",
      {"script", "setup", "out", "program", "rate", "db", "name", "robots", "force-profile", "study", "seed", "run"},
      {"measure-forces", "force-feedback"},
      runTeleop};
}

}  // namespace aramis::cli
