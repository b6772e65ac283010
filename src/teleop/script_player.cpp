#include "aramis/teleop/script_player.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "aramis/io/csv.hpp"

namespace aramis::teleop {

ScriptConsole::ScriptConsole(const Program& program, ConsoleScript script) : script_(std::move(script)) {
  for (const auto& [role, name] : program.pedals) pedal_role_[name] = pedalRole(role).value_or(kEstop);
  for (std::size_t i = 0; i < program.connections.size() && i < static_cast<std::size_t>(kMaxMasters); ++i)
    masters_.push_back(program.connections[i].master);
  for (const io::MasterScriptRow& e : script_.rows) check(program, e);
}

ConsoleInput ScriptConsole::advanceTo(double t, double tolerance_s) {
  while (next_ < script_.rows.size() && script_.rows[next_].t_s <= t + tolerance_s) apply(script_.rows[next_++]);
  return at(t);
}

ConsoleInput ScriptConsole::at(double t) const {
  ConsoleInput in = input_;
  in.t_s = t;
  for (std::size_t m = 0; m < seen_.size(); ++m) in.masters[m].present = seen_[m];
  return in;
}

void ScriptConsole::apply(const io::MasterScriptRow& e) {
  if (e.is_activity) {
    input_.activity = e.activity;
    return;
  }
  if (e.is_pedal) {
    const auto it = pedal_role_.find(e.device.substr(6));
    if (it != pedal_role_.end()) input_.pedals[static_cast<std::size_t>(it->second)] = e.button;
    return;
  }
  const std::size_t m = masterIndex(e.device);
  input_.masters[m].phantom_T_stylus = e.pose.toTransform();
  input_.masters[m].button = e.button;
  seen_[m] = true;
}

std::size_t ScriptConsole::masterIndex(const std::string& device) const {
  for (std::size_t i = 0; i < masters_.size(); ++i)
    if (masters_[i] == device) return i;
  return masters_.size();
}

void ScriptConsole::check(const Program& program, const io::MasterScriptRow& e) const {
  const std::string where = "script line " + std::to_string(e.line) + ": ";
  if (e.is_activity) {
    if (e.activity != 0 && !program.activities.empty() && !program.activities.count(e.activity))
      throw std::invalid_argument(where + "activity " + std::to_string(e.activity) +
                                  " is not an activity code of program '" + program.name + "'");
    return;
  }
  if (e.is_pedal && !pedal_role_.count(e.device.substr(6)))
    throw std::invalid_argument(where + "pedal '" + e.device.substr(6) + "' has no role in program '" + program.name +
                                "'");
  if (!e.is_pedal && masterIndex(e.device) >= masters_.size())
    throw std::invalid_argument(where + "program '" + program.name + "' does not connect " + e.device);
}

bool ConsoleScript::hasPedal(const std::string& name) const {
  for (const io::MasterScriptRow& e : rows)
    if (e.is_pedal && e.device == "pedal-" + name) return true;
  return false;
}

ConsoleScript ConsoleScript::read(const std::filesystem::path& file) {
  ConsoleScript script;
  script.rows = io::timeOrdered(io::readMasterScript(file));
  if (script.rows.empty()) throw io::CsvError(file.string() + ": no rows");
  return script;
}

void appendToRecording(const TeleopOutput& out, io::Recording& run) {
  for (std::size_t i = 0; i < out.tracks.size(); ++i) {
    const TrackCommand& tc = out.tracks[i];
    if (!tc.present) continue;
    io::TrajectorySample s;
    s.t = out.t_s;
    s.position = tc.basis_T_tip.translation();
    s.orientation = kinematics::Quaternion(tc.basis_T_tip.linear()).normalized();
    s.grip = tc.grip;
    run.tracks[static_cast<int>(i) + 1].push_back(s);
  }
}

void appendCycle(const TeleopOutput& out, const ConsoleInput& in, io::Recording& run,
                 std::vector<std::pair<double, std::int32_t>>& activity) {
  appendToRecording(out, run);
  for (std::size_t i = 0; i < out.tracks.size(); ++i)
    if (out.tracks[i].present && in.gauge_force_n[i])
      run.tracks[static_cast<int>(i) + 1].back().force = *in.gauge_force_n[i];
  if (activity.empty() || activity.back().second != out.activity) activity.emplace_back(out.t_s, out.activity);
}

namespace {

void count(const TeleopOutput& out, PlayReport& report) {
  ++report.cycles;
  if (out.flags.collision_blocked) ++report.collision_blocked_cycles;
  for (const TrackCommand& tc : out.tracks)
    if (tc.unreachable) {
      ++report.unreachable_cycles;
      break;
    }
  if (out.flags.estop && report.estop_at_s < 0.0) report.estop_at_s = out.t_s;
}

}  // namespace

PlayReport playScript(TeleopSession& session, const ConsoleScript& script, const PlayOptions& options,
                      const CycleSink& sink) {
  if (!(options.session_rate_hz > 0.0) || !(options.output_rate_hz > 0.0))
    throw std::invalid_argument("play: rates must be positive");
  ScriptConsole console(session.program(), script);
  PlayReport report;
  report.auto_connected = !script.hasPedal(session.program().pedal("startstop"));
  const double dt = 1.0 / options.session_rate_hz;
  const double t0 = script.start_s();
  // Move into the situs before t0.
  const double t_in = t0 - session.program().move_in_s - 10.0 * dt;
  session.start(t_in);
  const auto n_in = static_cast<long>(std::ceil((t0 - t_in) / dt));
  // Real-time pacing: one step per period. A step that comes late is taken at once, but the schedule never runs
  // more than one period ahead of the wall clock: after a stall (a loaded machine) the session does not catch up
  // in a burst of steps faster than the robots can follow, which made the tips lag the session's time stamps.
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
  Clock::time_point due = Clock::now();
  const auto pace = [&] {
    if (!options.realtime) return;
    due += period;
    const Clock::time_point now = Clock::now();
    if (now > due + period) {
      due = now;
    } else {
      std::this_thread::sleep_until(due);
    }
  };
  for (long k = 0; k < n_in; ++k) {
    pace();
    ConsoleInput in = console.at(t_in + static_cast<double>(k) * dt);
    if (options.before_step) options.before_step(in);
    const TeleopOutput& out = session.step(in);
    if (sink) sink(out);
  }
  const auto cycles = static_cast<long>(std::floor((script.end_s() - t0) / dt + 1e-9)) + 1;
  const double output_every = options.session_rate_hz / options.output_rate_hz;
  double next_output = 0.0;
  report.step_us.reserve(static_cast<std::size_t>(cycles));
  for (long k = 0; k < cycles; ++k) {
    const double t = t0 + static_cast<double>(k) * dt;
    ConsoleInput in = console.advanceTo(t);
    if (report.auto_connected && k == 0) in.pedals[kStartStop] = true;
    if (options.before_step) options.before_step(in);
    pace();
    // Stylus sample -> joint command sent: the session step and the sink (which streams to the robot threads).
    const auto start = Clock::now();
    const TeleopOutput& out = session.step(in);
    if (sink) sink(out);
    report.step_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
    count(out, report);
    if (static_cast<double>(k) + 1e-9 >= next_output) {
      appendToRecording(out, report.run);
      next_output += output_every;
    }
  }
  report.final_phase = session.phase();
  return report;
}

}  // namespace aramis::teleop
