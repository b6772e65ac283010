#pragma once
// Plays a master-console script (docs/formats/console-script.md) through a TeleopSession at the
// PHANToM rate, the way `aramis-cli teleop` and the GUI's replay do: the
// instruments move into the situs before t = 0, the masters connect on the
// script's startstop pedal (or at t = 0 when the script never presses it), and
// what the instruments did is sampled in format 1 in the script's time base.
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "aramis/io/master_script.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/teleop/teleop_session.hpp"

namespace aramis::teleop {

// A master-console script (docs/formats/console-script.md) as the player applies it: the rows of io::readMasterScript,
// the one reader of the format, in time order (stable for equal times).
struct ConsoleScript {
  std::vector<io::MasterScriptRow> rows;
  double start_s() const { return rows.empty() ? 0.0 : rows.front().t_s; }
  double end_s() const { return rows.empty() ? 0.0 : rows.back().t_s; }
  bool hasPedal(const std::string& name) const;
  // Throws io::CsvError naming the file and line; a script without rows is refused.
  static ConsoleScript read(const std::filesystem::path& file);
};

// The script's devices on a session's console input, as playScript and the GUI's Online panel apply them: each
// stylus's pose and each pedal's state hold until the device's next row; `activity` rows set the activity.
class ScriptConsole {
 public:
  // Throws std::invalid_argument naming the script line for a device or pedal `program` does not know, or an
  // activity code it does not list. Keeps a copy of the script.
  ScriptConsole(const Program& program, ConsoleScript script);

  const ConsoleScript& script() const { return script_; }

  // Applies the rows up to script time `t` (within `tolerance_s`) not applied yet; the console then, t_s = t.
  ConsoleInput advanceTo(double t, double tolerance_s = 1e-12);
  // The console as the rows applied so far left it, t_s = t.
  ConsoleInput at(double t) const;

 private:
  void apply(const io::MasterScriptRow& e);
  std::size_t masterIndex(const std::string& device) const;
  void check(const Program& program, const io::MasterScriptRow& e) const;

  ConsoleScript script_;
  std::vector<std::string> masters_;             // the program's connections' masters, in order
  std::map<std::string, PedalRole> pedal_role_;  // by pedal name (the device without "pedal-")
  std::size_t next_ = 0;
  ConsoleInput input_;
  std::array<bool, kMaxMasters> seen_{};
};

struct PlayOptions {
  double session_rate_hz = 1000.0;  // PHANToM servo rate: session steps
  double output_rate_hz = 1000.0;   // format-1 rows per track per second
  bool realtime = false;            // pace the steps by the wall clock (robots in the loop)
  // Called with each cycle's console input just before the session steps on it: where the binding to the
  // ControlUnit puts the measured forces (\"measure forces\") in.
  std::function<void(ConsoleInput&)> before_step;
};

struct PlayReport {
  io::Recording run;  // every present track, t from the script's first row to its last
  std::size_t cycles = 0;
  std::size_t collision_blocked_cycles = 0;
  std::size_t unreachable_cycles = 0;  // cycles in which some track's IK failed (its command held)
  double estop_at_s = -1.0;            // < 0: never
  bool auto_connected = false;         // the script has no startstop pedal: connected at t = 0
  std::vector<double> step_us;         // session step + sink per cycle: stylus sample -> joint command sent
  SessionPhase final_phase = SessionPhase::Idle;
};

// One format-1 row per present track of a cycle output (tip pose and grip), appended to `run`.
void appendToRecording(const TeleopOutput& out, io::Recording& run);
// The same with the cycle's measured forces in the rows, and the activity code appended to `activity` when it
// changed (the run of a live or scripted console session).
void appendCycle(const TeleopOutput& out, const ConsoleInput& in, io::Recording& run,
                 std::vector<std::pair<double, std::int32_t>>& activity);

// Called after every session step with its output (the binding to robots or a recorder).
using CycleSink = std::function<void(const TeleopOutput&)>;

// Throws std::invalid_argument naming the script line for a device or pedal the program does not know.
PlayReport playScript(TeleopSession& session, const ConsoleScript& script, const PlayOptions& options,
                      const CycleSink& sink = {});

}  // namespace aramis::teleop
