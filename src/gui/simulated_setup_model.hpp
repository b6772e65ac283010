#pragma once
// The GUI's models over the simulated set-up (thesis 3.5):
//  * SimulatedSetupModel: the default simulated set-up for real. control::SimulatedSetUp starts every
//    simulator the set-up's link settings name (one aramis-simrobot per track, the simulated amplifier and
//    aramis-forced forwarding its forces); a ControlUnit streams to them with the collision gate (the set-up's
//    scene and the user's scene objects: control::SceneCollisionGate on the model's board), with a
//    simulated instrument per track and the console's simulated PHANToMs. The adapter between the GUI and
//    the control layer.
//  * OfflineSetupModel: no processes; commands take effect at once (within the joint limits). For
//    deterministic pictures (--offline) and for tests of views that need no robot controller.
#include <map>
#include <memory>
#include <vector>

#include "setup_model.hpp"

namespace aramis::control {
class ControlUnit;
class SceneObstacleBoard;
class SimulatedSetUp;
}  // namespace aramis::control

namespace aramis::gui {

class SimulatedSetupModel final : public SetupModel {
 public:
  // Starts the simulators and the control unit and waits until every robot streams; throws
  // std::runtime_error (or hal::LinkError) when the simulated set-up would not come up.
  SimulatedSetupModel(const SetUp& setup, const std::vector<ConsolePlacement>& console);
  ~SimulatedSetupModel() override;

  const SetUp& setup() const override { return setup_; }
  TrackState track(int track_id) const override;
  void command(int track_id, const kin::Joints& q) override;
  void commandInstrument(int track_id, const hal::InstrumentJoints& q) override;
  // Off after servos off and after an emergency stop (collision gate, link fault); on again restarts.
  bool servosOn() const override;
  void setServos(bool on) override;
  std::size_t phantomCount() const override { return console_.size(); }
  PhantomState phantom(std::size_t index) const override;
  void setPhantomForce(std::size_t index, const kin::Vector3& force_N) override;
  std::string status() const override;
  control::ControlUnit* controlUnit() override { return unit_.get(); }
  // Published on the gate's board (control/scene_gate.hpp), the running unit's gate and later ones read it.
  void setSceneObjects(const std::vector<collision::SceneObject>& objects) override;

 private:
  void start(const std::map<int, kin::Joints>& initial);
  void stop();

  SetUp setup_;
  std::vector<ConsolePlacement> console_;
  std::vector<kin::Vector3> forces_;
  std::map<int, kin::Joints> last_;                           // measured joints when the servos went off
  std::shared_ptr<control::SceneObstacleBoard> scene_board_;  // outlives the units: a restart gates with it too
  std::unique_ptr<control::ControlUnit> unit_;
  std::unique_ptr<control::SimulatedSetUp> robots_;
};

class OfflineSetupModel final : public SetupModel {
 public:
  OfflineSetupModel(const SetUp& setup, const std::vector<ConsolePlacement>& console);

  const SetUp& setup() const override { return setup_; }
  TrackState track(int track_id) const override;
  void command(int track_id, const kin::Joints& q) override;
  void commandInstrument(int track_id, const hal::InstrumentJoints& q) override;
  bool servosOn() const override { return servos_; }
  void setServos(bool on) override { servos_ = on; }
  std::size_t phantomCount() const override { return phantoms_.size(); }
  PhantomState phantom(std::size_t index) const override { return phantoms_.at(index); }
  void setPhantomForce(std::size_t index, const kin::Vector3& force_N) override;
  std::string status() const override { return "offline (no robot controllers)"; }

 private:
  TrackState& state(int track_id);
  SetUp setup_;
  std::map<int, TrackState> tracks_;
  std::vector<PhantomState> phantoms_;
  bool servos_ = true;
};

}  // namespace aramis::gui
