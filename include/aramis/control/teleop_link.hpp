#pragma once
// TeleopLink (thesis 3.4.1, docs/teleop.md "One robot loop"): the binding of a teleop::TeleopSession to the
// robots of a ControlUnit, the one code path of `aramis-cli teleop` and the GUI's online panel.
//
// Every session cycle:
//   - before the step, takeForces(): "measure forces" puts each instrument's force from the unit's force
//     exchange (times the link's feedback gain) into the console input;
//   - after the step, command(): the offset pedal resets the sensor offsets, the activity annotation goes to the
//     unit (recorded with every robot sample), the emergency-stop pedal stops the unit, and each present
//     track's joints stream to its robot thread; the cycle is returned as the robots did it (each track's
//     measured joints and the tip from them, the instrument joints as commanded) and sampled into run().
//
// Two ways to get a unit:
//   - owned (CLI): TeleopLink(setup, options) builds a ControlUnit from the set-up's link settings, connects its
//     devices through the Launcher (every one simulated, or exactly what the set-up file names) with the
//     collision gate, attaches the recorder (robot threads push every tick: measured joints, tip, force,
//     activity) and starts the unit; a robot that does not stand at the session's start posture is refused
//     before anything moves;
//   - bound (GUI): TeleopLink(unit, robots) uses a ControlUnit that is already running (its owner keeps it and
//     its simulators); no recorder can be attached to a running unit, the caller stores run() instead.
// Not thread-safe: one session thread calls takeForces() and command().
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "aramis/control/control_unit.hpp"
#include "aramis/control/link_settings.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/kinematics/arm_kinematics.hpp"
#include "aramis/storage/recorder.hpp"
#include "aramis/teleop/teleop_session.hpp"

namespace aramis::control {

class Launcher;

struct TeleopLinkOptions {
  std::map<int, kinematics::Joints> initial;    // where the robots start (the session's retracted posture)
  bool robots = true;                           // stream to the robots; false: the session's commands only
  bool simulated = true;                        // every device simulated; false: what the set-up file names
  double start_tolerance_deg = 0.5;             // a real robot farther than this from `initial` is refused
  bool forces = false;                          // start the force chain ("measure forces")
  std::string force_profile;                    // the simulated contact force (aramis-simamp --profile), "" default
  std::unique_ptr<storage::Recorder> recorder;  // attached to the unit before it starts (robots only)
  // The live console (ConsoleLoop): the set-up's PHANToMs (links.phantoms) and pedal device (links.pedals) through
  // the launcher, and any further master devices, attached to the unit before it starts.
  bool masters = false;
  bool pedals = false;
  std::vector<std::unique_ptr<hal::PhantomDevice>> phantoms;
};

class TeleopLink {
 public:
  // Owned unit: throws LaunchError (a device the set-up names cannot be connected, or a robot stands elsewhere
  // than `initial`) before anything moved.
  TeleopLink(const model::SetUp& setup, TeleopLinkOptions options);
  // A running unit: `robots` false leaves the robots alone (simulation only); forces are taken when the unit has
  // a force sensor.
  TeleopLink(ControlUnit& unit, bool robots);
  ~TeleopLink();
  TeleopLink(const TeleopLink&) = delete;
  TeleopLink& operator=(const TeleopLink&) = delete;

  // "Measure forces": instrument k's force on track k, faded by the force link's gain.
  void takeForces(teleop::ConsoleInput& in) const;
  bool forces() const;
  // Streams the cycle to the robots and returns it as the robots did it (`out` itself without robots).
  const teleop::TeleopOutput& command(const teleop::TeleopOutput& out);
  // Rows of run(): from session time `from_s`, one per track every `every_s`.
  void sampleRun(double from_s, double every_s);
  io::Recording& run() { return run_; }

  bool robots() const { return robots_; }
  ControlUnit& unit() { return *unit_; }
  Launcher* launcher() const { return launcher_.get(); }  // the owned unit's devices (nullptr when bound)
  storage::Recorder* recorder() const { return unit_->recorder(); }
  // Ends the owned unit's loops (drains its recorder); nothing for a bound unit.
  void stop();
  // The unit stopped for another reason than the emergency-stop pedal (a link fault, the collision gate).
  bool linkLost() const;
  std::string stopReason() const { return unit_->stopReason(); }

  static constexpr const char* kPedalReason = "emergency-stop pedal";

 private:
  void bindKinematics();
  void addMeasuredForces(const teleop::TeleopOutput& done);

  std::unique_ptr<LinkSettings> links_;  // owned unit only
  std::unique_ptr<ControlUnit> owned_;
  ControlUnit* unit_ = nullptr;
  std::unique_ptr<Launcher> launcher_;
  bool robots_ = true;
  bool forces_ = false;
  std::map<int, kinematics::ArmKinematics> kinematics_;
  io::Recording run_;
  teleop::TeleopOutput measured_;
  double run_from_s_ = -1e300, run_every_s_ = 0.001, next_row_s_ = -1e300;
};

}  // namespace aramis::control
