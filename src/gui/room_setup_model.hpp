#pragma once
// The GUI's models over the set-up (thesis 3.5):
//  * RoomSetUpModel: the devices the set-up file's links name, real or simulated, through control::Launcher
//    (docs/control.md "Launching the set-up"): robot controllers, the PHANToMs of links.phantoms (else the
//    console file's), the force chain and the pedals; a ControlUnit streams to the robots with the collision
//    gate (the set-up's scene and the user's scene objects: control::SceneCollisionGate on the model's
//    board) and a simulated instrument per track while the servos are on. The launcher (and so every link and
//    simulator, with its posture) lives as long as the model; a unit lives from servos on to servos off. The
//    adapter between the GUI and the control layer.
//  * OfflineSetUpModel: no processes; commands take effect at once (within the joint limits). For
//    deterministic pictures (--offline) and for tests of views that need no robot controller.
#include <map>
#include <memory>
#include <vector>

#include "setup_model.hpp"

namespace aramis::control {
class ControlUnit;
class Launcher;
class SceneObstacleBoard;
}  // namespace aramis::control

namespace aramis::gui {

class RoomSetUpModel final : public SetUpModel {
 public:
  // `start`: connect every device, switch the servos on and start the unit now (what a set-up whose devices are
  // all simulated wants); throws control::LaunchError naming the device and its set-up key. Without it every
  // device stays disconnected until the devices view (or setServos) connects it.
  RoomSetUpModel(const model::SetUp& setup, const std::vector<ConsolePlacement>& console, bool start = true);
  ~RoomSetUpModel() override;

  const model::SetUp& setup() const override { return setup_; }
  TrackState track(int track_id) const override;
  void command(int track_id, const kinematics::Joints& q) override;
  void commandInstrument(int track_id, const hal::InstrumentServos& q) override;
  // Off after servos off and after an emergency stop (collision gate, link fault); on again restarts.
  bool servosOn() const override;
  void setServos(bool on) override;
  std::size_t phantomCount() const override { return console_.size(); }
  PhantomState phantom(std::size_t index) const override;
  void setPhantomForce(std::size_t index, const kinematics::Vector3& force_N) override;
  std::string status() const override;
  control::ControlUnit* controlUnit() override { return unit_.get(); }
  control::Launcher* launcher() override { return launcher_.get(); }
  bool startRecording(std::unique_ptr<storage::Recorder> recorder) override;
  void setCollisionRules(const collision::CollisionRules& rules) override;
  std::optional<RecordingSummary> stopRecording() override;
  // Whether every device the set-up names is simulated (then the application starts them without asking).
  static bool allSimulated(const model::SetUp& setup);
  // Published on the gate's board (control/scene_gate.hpp), the running unit's gate and later ones read it.
  void setSceneObjects(const std::vector<collision::SceneObject>& objects) override;

 private:
  void start(std::unique_ptr<storage::Recorder> recorder = {});  // throws control::LaunchError
  void stop(bool servos_off = true);

  model::SetUp setup_;
  std::vector<ConsolePlacement> console_;
  std::vector<kinematics::Vector3> forces_;
  std::map<int, kinematics::Joints> last_;  // measured joints when the servos went off
  std::string error_;                       // why the servos could not be switched on
  std::unique_ptr<control::Launcher> launcher_;
  std::shared_ptr<control::SceneObstacleBoard> scene_board_;
  collision::CollisionRules rules_;  // of the gate  // outlives the units: a restart gates with it too
  std::unique_ptr<control::ControlUnit> unit_;
};

class OfflineSetUpModel final : public SetUpModel {
 public:
  OfflineSetUpModel(const model::SetUp& setup, const std::vector<ConsolePlacement>& console);

  const model::SetUp& setup() const override { return setup_; }
  TrackState track(int track_id) const override;
  void command(int track_id, const kinematics::Joints& q) override;
  void commandInstrument(int track_id, const hal::InstrumentServos& q) override;
  bool servosOn() const override { return servos_; }
  void setServos(bool on) override { servos_ = on; }
  std::size_t phantomCount() const override { return phantoms_.size(); }
  PhantomState phantom(std::size_t index) const override { return phantoms_.at(index); }
  void setPhantomForce(std::size_t index, const kinematics::Vector3& force_N) override;
  std::string status() const override { return "offline (no robot controllers)"; }

 private:
  TrackState& state(int track_id);
  model::SetUp setup_;
  std::map<int, TrackState> tracks_;
  std::vector<PhantomState> phantoms_;
  bool servos_ = true;
};

}  // namespace aramis::gui
