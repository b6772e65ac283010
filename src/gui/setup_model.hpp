#pragma once
// The model interface the GUI's views and widgets talk to (thesis 3.5): the state of
// the robots, instruments and PHANToMs of a set-up and the commands a person may give.
// Models never know their views: the main window reads them on its timer (updateGUI).
// No Qt here. Every method is called from the GUI thread.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aramis/collision/collision_model.hpp"
#include "aramis/collision/scene_objects.hpp"
#include "aramis/hal/instrument.hpp"
#include "aramis/hal/phantom_device.hpp"
#include "aramis/kinematics/frame.hpp"
#include "aramis/kinematics/phantom.hpp"
#include "aramis/kinematics/trocar.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/storage/recorder.hpp"

namespace aramis::control {
class ControlUnit;
class Launcher;
}  // namespace aramis::control

namespace aramis::gui {

struct TrackState {
  kinematics::Joints measured = kinematics::Joints::Zero();   // what the robot reports
  kinematics::Joints commanded = kinematics::Joints::Zero();  // what was sent to it (after limits and gating)
  hal::InstrumentServos instrument;                           // the instrument's servo joints (read back)
};

// What a recording through the unit's recorder stored (SetUpModel::stopRecording).
struct RecordingSummary {
  storage::Id session = 0;
  storage::RecorderCounters counters;
};

struct PhantomState {
  std::string name;                                                     // "phantom-right"
  kinematics::Transform basis_T_p = kinematics::Transform::Identity();  // where the device stands in the 3D view
  hal::StylusState stylus;                                              // pose in the device frame P
  kinematics::Vector3 force_N = kinematics::Vector3::Zero();            // the force last asked for
  double peak_force_n = 0.0;                                            // the device's peak force
};

class SetUpModel {
 public:
  virtual ~SetUpModel() = default;
  SetUpModel() = default;
  SetUpModel(const SetUpModel&) = delete;
  SetUpModel& operator=(const SetUpModel&) = delete;

  virtual const model::SetUp& setup() const = 0;
  std::vector<int> trackIds() const;

  // Throws std::out_of_range for a track the set-up lacks.
  virtual TrackState track(int track_id) const = 0;
  // The target posture of a robot; it moves there within its joint and speed limits.
  virtual void command(int track_id, const kinematics::Joints& q) = 0;
  virtual void commandInstrument(int track_id, const hal::InstrumentServos& q) = 0;

  // Servo power of all robots (the control unit switches every link together).
  virtual bool servosOn() const = 0;
  virtual void setServos(bool on) = 0;

  virtual std::size_t phantomCount() const = 0;
  virtual PhantomState phantom(std::size_t index) const = 0;
  virtual void setPhantomForce(std::size_t index, const kinematics::Vector3& force_N) = 0;

  // One line for the status bar: "streaming", "stopped: <reason>", "offline".
  virtual std::string status() const = 0;
  // The running control unit behind the robots (the online panel binds its teleoperation to it); nullptr when
  // there is none (offline, servos off).
  virtual control::ControlUnit* controlUnit() { return nullptr; }
  // The devices behind the model (the devices view connects them one by one); nullptr offline.
  virtual control::Launcher* launcher() { return nullptr; }
  // Recording through the unit's recorder, like aramis-cli teleop --db: every robot tick of every track. The
  // running unit is replaced by one with `recorder` attached (the links and servos stay, the arms hold where
  // they are); false when the model cannot record (offline, servos off). controlUnit() changes.
  virtual bool startRecording(std::unique_ptr<storage::Recorder> /*recorder*/) { return false; }
  // Ends it: the recorder drains into the store; the unit goes on without one. Empty when none was running.
  virtual std::optional<RecordingSummary> stopRecording() { return std::nullopt; }
  // The collision rules of the robots' gate (a skill runs with the contacts its instantiation allowed): a
  // running unit is replaced by one gated so (the arms hold meanwhile). controlUnit() may change.
  virtual void setCollisionRules(const collision::CollisionRules& /*rules*/) {}
  // The user's scene objects (the scene browser's) for the robots' collision gate: the running control unit's
  // gate and that of every unit started later test the commanded joints against them too. Without robots
  // (offline) nothing is gated and this does nothing.
  virtual void setSceneObjects(const std::vector<collision::SceneObject>& /*objects*/) {}
};

// The instrument joints of the arm model (kinematics/trocar.hpp) from the instrument's servo joints, as
// hal/simulated_instrument.hpp maps them: shaft roll -> roll, wrist -> pitch, the mean of the fingers -> yaw.
kinematics::InstrumentJoints armInstrumentJoints(const hal::InstrumentServos& servo);

// The PHANToMs of the master console as the GUI shows them (models/gui/console.json,
// docs/formats/gui-console.md): device file and base position in the basis frame.
struct ConsolePlacement {
  std::string device;  // a name under models/devices/ or a path
  kinematics::Transform basis_T_p = kinematics::Transform::Identity();
  kinematics::PhantomGeometry geometry;  // of the device's "model" (models/phantoms/)
};
// Throws ConfigError naming the file and key.
std::vector<ConsolePlacement> loadConsole(const std::string& name_or_path = "console");

}  // namespace aramis::gui
