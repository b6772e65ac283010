// aramis-cli teleop (formats.md 4): plays a master-console script through the
// same TeleopSession the GUI runs, against the set-up's robots, and writes what
// the instruments did in format 1.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <thread>

#include "aramis/control/simulated_setup.hpp"
#include "aramis/io/csv.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/storage/recorder.hpp"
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
  const kin::Vector3& p = tc.basis_T_tip.translation();
  const kin::Quaternion q(tc.basis_T_tip.linear());
  const double pose[7] = {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
  std::copy(std::begin(pose), std::end(pose), std::begin(row.pose));
  row.has_joints = true;
  for (int j = 0; j < kin::kRobotDof; ++j) row.joints[j] = tc.joints.robot[j];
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

std::unique_ptr<storage::Recorder> startRecorder(const Args& args, const SetUp& setup, const teleop::Program& program,
                                                 const std::string& script) {
  storage::RecorderConfig config;
  config.url = *args.get("db");
  config.session.name = args.get("name").value_or(std::filesystem::path(script).stem().string());
  config.session.setup = setup.name;
  config.session.program = program.name;
  config.session.operator_name = "aramis-cli teleop";
  config.tracks.clear();
  for (const Track& t : setup.tracks) config.tracks.push_back(t.id);
  return std::make_unique<storage::Recorder>(config, storage::Recorder::Connector{}, [](const std::string& line) {
    std::fprintf(stderr, "%s\n", line.c_str());
  });
}

// The simulated set-up in the loop (control::SimulatedSetUp, from the set-up's link settings): one
// aramis-simrobot per track behind a ControlUnit (--robots sim) and, with "measure forces", the simulated
// amplifier -> aramis-forced -> UDP chain into the unit's force-acquisition thread. The session's commands
// stream to the robot threads; RUN.csv holds what the robots did (FK of the measured joints).
class RobotLoop {
 public:
  RobotLoop(const SetUp& setup, const std::map<int, kin::Joints>& initial, bool robots, bool forces,
            const std::string& force_profile)
      : links_(control::LinkSettings::load(setup)), unit_(setup, links_.unitOptions()), robots_(robots) {
    control::SimulatedSetUpOptions options;
    options.initial = initial;
    options.robots = robots;
    options.forces = forces;
    options.force_profile = force_profile;
    sims_ = std::make_unique<control::SimulatedSetUp>(unit_, links_, options);
    if (robots) unit_.useCollisionGate();
    unit_.start();
    sims_->waitReady();
    for (const Track& t : setup.tracks) kinematics_.emplace(t.id, t.kinematics());
  }
  ~RobotLoop() { sims_.reset(); }
  RobotLoop(const RobotLoop&) = delete;
  RobotLoop& operator=(const RobotLoop&) = delete;

  // "Measure forces": each track's force from the unit's force exchange (instrument k on track k), faded by the
  // force link's gain; no force while the link is silent and the gain is down.
  void takeForces(teleop::ConsoleInput& in) const {
    if (!sims_->forces()) return;
    for (std::size_t i = 0; i < in.gauge_force_n.size(); ++i)
      in.gauge_force_n[i] = unit_.feedbackForce(static_cast<int>(i) + 1);
  }

  // Streams the cycle's commands to the robot threads and returns the cycle as the robots did it: each
  // track's tip from its measured joints (the instrument joints as commanded).
  const teleop::TeleopOutput& command(const teleop::TeleopOutput& out, double t0, double output_every_s) {
    if (out.flags.reset_force_offsets) unit_.resetForceOffsets();
    unit_.setActivity(out.activity);
    if (!robots_) return out;
    if (out.flags.estop) unit_.emergencyStop("emergency-stop pedal");
    measured_ = out;
    for (std::size_t i = 0; i < out.tracks.size(); ++i) {
      if (!out.tracks[i].present) continue;
      const int id = static_cast<int>(i) + 1;
      if (!unit_.emergencyStopped()) unit_.command(id, out.tracks[i].joints.robot);
      const control::RobotSample r = unit_.robot(id);
      teleop::TrackCommand& m = measured_.tracks[i];
      for (int k = 0; k < kin::kRobotDof; ++k) m.joints.robot[k] = r.measured[static_cast<std::size_t>(k)];
      m.basis_T_tip = kinematics_.at(id).tipPose(m.joints);
    }
    if (out.t_s >= t0 - 1e-9 && out.t_s + 1e-9 >= next_output_) {
      next_output_ = out.t_s + output_every_s - 1e-9;
      teleop::appendToRecording(measured_, run_);
    }
    return measured_;
  }
  bool robots() const { return robots_; }
  io::Recording& run() { return run_; }
  bool linkLost() const { return unit_.emergencyStopped() && unit_.stopReason() != "emergency-stop pedal"; }
  std::string stopReason() const { return unit_.stopReason(); }

 private:
  control::LinkSettings links_;
  control::ControlUnit unit_;
  bool robots_;
  std::unique_ptr<control::SimulatedSetUp> sims_;
  std::map<int, kin::ArmKinematics> kinematics_;
  io::Recording run_;
  teleop::TeleopOutput measured_;
  double next_output_ = -1e300;
};

// The joints of every track in the session's first (retracted) posture: where the simulators start.
std::map<int, kin::Joints> retractedPostures(teleop::TeleopSession& session, double t) {
  teleop::ConsoleInput in;
  in.t_s = t;
  const teleop::TeleopOutput& out = session.step(in);
  std::map<int, kin::Joints> q;
  for (std::size_t i = 0; i < out.tracks.size(); ++i)
    if (out.tracks[i].present) q[static_cast<int>(i) + 1] = out.tracks[i].joints.robot;
  return q;
}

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
  const SetUp setup = SetUp::loadNamed(args.get("setup").value_or("default"));
  const teleop::Program program = teleop::Program::loadNamed(args.get("program").value_or("two-arms-manual"));
  teleop::PlayOptions options;
  options.output_rate_hz = args.number("rate", options.output_rate_hz);
  if (!(options.output_rate_hz > 0.0 && options.output_rate_hz <= options.session_rate_hz))
    throw UsageError("--rate must lie in (0, 1000] Hz");
  const std::string out = args.require("out");
  Recording recording;
  if (args.get("db")) {
    recording.recorder = startRecorder(args, setup, program, args.require("script"));
    recording.t0 = script.start_s();
  }
  const std::string robots = args.get("robots").value_or("sim");
  if (robots != "sim" && robots != "model") throw UsageError("--robots must be sim or model");
  const bool forces = args.flag("measure-forces") || program.options.measure_forces;
  teleop::PlayReport report;
  std::unique_ptr<RobotLoop> loop;
  try {
    teleop::TeleopSession session(setup, program, options.session_rate_hz);
    if (args.flag("force-feedback")) session.setForceFeedback(true);
    if (robots == "sim" || forces) {
      loop = std::make_unique<RobotLoop>(setup, retractedPostures(session, script.start_s()), robots == "sim", forces,
                                         args.get("force-profile").value_or(""));
      options.realtime = true;
      if (forces) options.before_step = [&loop](teleop::ConsoleInput& in) { loop->takeForces(in); };
    }
    const double output_every = 1.0 / options.output_rate_hz;
    const teleop::CycleSink sink = [&](const teleop::TeleopOutput& o) {
      const teleop::TeleopOutput& done = loop ? loop->command(o, script.start_s(), output_every) : o;
      if (recording.recorder) recording.push(done);
    };
    report = teleop::playScript(session, script, options, sink);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  } catch (const hal::LinkError& e) {
    std::fprintf(stderr, "aramis-cli: %s\n", e.what());
    return kExitLinkLost;
  }
  if (recording.recorder) recording.recorder->stop();
  if (loop && loop->linkLost()) {
    std::fprintf(stderr, "aramis-cli: robots stopped: %s\n", loop->stopReason().c_str());
    return kExitLinkLost;
  }
  io::writeTrajectoryCsv(out, loop && loop->robots() ? loop->run() : report.run);
  printSummary(report, program.name);
  printRecording(recording.recorder.get());
  return kExitOk;
}

}  // namespace

Command teleopCommand() {
  return {
      "teleop",
      "play a master-console script against the set-up's robots (formats.md 4)",
      "usage: aramis-cli teleop --script SCRIPT.csv --setup SETUP --out RUN.csv [--program NAME|FILE]\n"
      "                         [--rate HZ] [--db URL [--name NAME]] [--robots sim|model]\n"
      "                         [--measure-forces [--force-profile SPEC]] [--force-feedback]\n\n"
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
      "Every simulator address, port and rate comes from the set-up's link settings.\n",
      {"script", "setup", "out", "program", "rate", "db", "name", "robots", "force-profile"},
      {"measure-forces", "force-feedback"},
      runTeleop};
}

}  // namespace aramis::cli
