#include "room_setup_model.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "aramis/control/control_unit.hpp"
#include "aramis/control/launcher.hpp"
#include "aramis/control/link_settings.hpp"
#include "aramis/control/scene_gate.hpp"
#include "aramis/hal/phantom_factory.hpp"
#include "aramis/hal/simulated_instrument.hpp"
#include "aramis/hal/simulated_phantom.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/model/json_reader.hpp"

namespace aramis::gui {

namespace {

std::string unknownTrack(int track_id) { return "the set-up has no track " + std::to_string(track_id); }

kinematics::Joints toJoints(const control::JointArray& a) {
  kinematics::Joints q;
  for (int j = 0; j < kinematics::kRobotDof; ++j) q[j] = a[static_cast<std::size_t>(j)];
  return q;
}

kinematics::Transform poseOf(const std::array<double, 16>& m) {
  kinematics::Transform t = kinematics::Transform::Identity();
  for (std::size_t k = 0; k < m.size(); ++k) t.matrix()(static_cast<int>(k % 4), static_cast<int>(k / 4)) = m[k];
  return t;
}

kinematics::Joints clampToLimits(const model::Track& t, const kinematics::Joints& q) {
  kinematics::Joints out = q;
  for (int j = 0; j < kinematics::kRobotDof; ++j) {
    const kinematics::JointLimits& l = t.robot.chain.limits(j);
    out[j] = std::clamp(q[j], l.min_rad, l.max_rad);
  }
  return out;
}

}  // namespace

RoomSetUpModel::RoomSetUpModel(const model::SetUp& setup, const std::vector<ConsolePlacement>& console, bool start_now)
    : setup_(setup),
      console_(console),
      forces_(console.size(), kinematics::Vector3::Zero()),
      scene_board_(std::make_shared<control::SceneObstacleBoard>()) {
  // Addresses, ports and rates from the set-up's link settings (docs/formats/setup.md); the PHANToMs of
  // links.phantoms, else the console file's devices.
  control::LinkSettings links = control::LinkSettings::load(setup_);
  if (links.phantoms.empty())
    for (std::size_t i = 0; i < console_.size(); ++i)
      links.phantoms.push_back({model::resolveModel("devices", console_[i].device), "console " + std::to_string(i)});
  control::LaunchOptions lo;
  lo.instruments = true;
  lo.hand_masters = true;  // a simulated master without a script is driven by hand (the online panel's master pad)
  launcher_ = std::make_unique<control::Launcher>(setup_, std::move(links), lo);
  if (start_now) start();
}

RoomSetUpModel::~RoomSetUpModel() {
  stop();
  launcher_.reset();
}

bool RoomSetUpModel::allSimulated(const model::SetUp& setup) {
  const control::LinkSettings links = control::LinkSettings::load(setup);
  for (const auto& r : links.robots)
    if (!r.simulated) return false;
  for (const auto& p : links.phantoms)
    if (!p.simulated && model::JsonReader::fromFile(p.device).string("backend") != "simulated") return false;
  return (!links.force.measure || links.simulators.amplifier) && links.pedals.simulated;
}

void RoomSetUpModel::start(std::unique_ptr<storage::Recorder> recorder) {
  control::ControlUnitOptions options;
  options.realtime = false;     // a desktop process: normal scheduling, no SCHED_FIFO warnings
  options.lock_memory = false;  // and no mlockall of the whole Qt/GL process
  auto unit = std::make_unique<control::ControlUnit>(setup_, launcher_->settings().unitOptions(options));
  launcher_->connectAll();
  launcher_->servosOn();
  launcher_->attach(*unit);
  unit->setGate(control::sceneCollisionGates(setup_, scene_board_, rules_));
  if (recorder) unit->attachRecorder(std::move(recorder));
  unit->start();
  unit_ = std::move(unit);
  try {
    launcher_->waitReady();
  } catch (...) {
    stop();
    throw;
  }
}

void RoomSetUpModel::stop(bool servos_off) {
  if (!unit_) return;
  for (const model::Track& t : setup_.tracks) last_[t.id] = toJoints(unit_->robot(t.id).measured);
  unit_->stop();
  launcher_->detach();
  if (servos_off) launcher_->servosOff();
  unit_.reset();
}

bool RoomSetUpModel::startRecording(std::unique_ptr<storage::Recorder> recorder) {
  if (!servosOn() || unit_->recorder() != nullptr) return false;
  stop(false);
  try {
    start(std::move(recorder));
  } catch (const std::exception& e) {
    error_ = e.what();
    return false;
  }
  return true;
}

std::optional<RecordingSummary> RoomSetUpModel::stopRecording() {
  if (!unit_ || unit_->recorder() == nullptr) return std::nullopt;
  const bool estopped = unit_->emergencyStopped();
  unit_->stop();  // the robot threads end, then the recorder drains into the store
  RecordingSummary summary{unit_->recorder()->session(), unit_->recorder()->counters()};
  stop(estopped);
  if (!estopped) {
    try {
      start();
    } catch (const std::exception& e) {
      error_ = e.what();
    }
  }
  return summary;
}

void RoomSetUpModel::setCollisionRules(const collision::CollisionRules& rules) {
  const bool same = rules.self_collision == rules_.self_collision &&
                    rules.instrument_vs_instrument == rules_.instrument_vs_instrument &&
                    rules.instrument_wrist_contacts == rules_.instrument_wrist_contacts &&
                    rules.body_names == rules_.body_names && rules.tolerance_mm == rules_.tolerance_mm;
  rules_ = rules;
  if (same || !servosOn() || unit_->recorder() != nullptr) return;
  stop(false);
  try {
    start();
  } catch (const std::exception& e) {
    error_ = e.what();
  }
}

void RoomSetUpModel::setSceneObjects(const std::vector<collision::SceneObject>& objects) {
  scene_board_->publish(objects);
}

void RoomSetUpModel::setServos(bool on) {
  if (!on) {
    stop();  // also a halted unit (after an emergency stop) is cleared
    return;
  }
  if (servosOn()) return;
  stop();  // after an emergency stop: the halted unit is replaced
  try {
    error_.clear();
    start();
  } catch (const std::exception& e) {
    error_ = e.what();
  }
}

bool RoomSetUpModel::servosOn() const { return unit_ != nullptr && !unit_->emergencyStopped(); }

TrackState RoomSetUpModel::track(int track_id) const {
  const model::Track& t = setup_.track(track_id);
  TrackState s;
  if (!unit_) {
    const auto it = last_.find(t.id);
    s.measured = s.commanded = it == last_.end() ? t.home : it->second;
    return s;
  }
  const control::RobotSample r = unit_->robot(t.id);
  s.measured = toJoints(r.measured);
  s.commanded = toJoints(r.commanded);
  if (r.has_instrument)
    s.instrument = {r.instrument_measured[0], r.instrument_measured[1], r.instrument_measured[2],
                    r.instrument_measured[3]};
  return s;
}

void RoomSetUpModel::command(int track_id, const kinematics::Joints& q) {
  const model::Track& t = setup_.track(track_id);
  if (unit_ && !unit_->emergencyStopped()) unit_->command(t.id, clampToLimits(t, q));
}

void RoomSetUpModel::commandInstrument(int track_id, const hal::InstrumentServos& q) {
  setup_.track(track_id);
  if (!unit_) return;
  if (unit_->instrument(track_id) && !unit_->emergencyStopped()) unit_->commandInstrument(track_id, q);
}

PhantomState RoomSetUpModel::phantom(std::size_t index) const {
  PhantomState s;
  s.name = console_.at(index).device;
  s.basis_T_p = console_.at(index).basis_T_p;
  s.force_N = forces_.at(index);
  s.peak_force_n = console_.at(index).geometry.max_force_n;
  if (!unit_ || index >= unit_->phantomCount()) return s;
  const control::PhantomSample p = unit_->phantom(index);
  s.stylus.t_s = p.t_s;
  s.stylus.pose = poseOf(p.pose);
  s.stylus.joints_rad = kinematics::Vector3(p.joints_rad[0], p.joints_rad[1], p.joints_rad[2]);
  s.stylus.button = p.button;
  s.stylus.in_inkwell = p.in_inkwell;
  s.stylus.frame = p.frame;
  return s;
}

void RoomSetUpModel::setPhantomForce(std::size_t index, const kinematics::Vector3& force_N) {
  forces_.at(index) = force_N;
  if (unit_ && index < unit_->phantomCount()) unit_->setForce(index, force_N);
}

std::string RoomSetUpModel::status() const {
  if (!unit_) return error_.empty() ? "servos off" : "servos off: " + error_;
  if (unit_->emergencyStopped()) return "stopped: " + unit_->stopReason();
  std::size_t simulated = 0, robots = 0;
  for (const control::DeviceStatus& d : launcher_->devices()) {
    if (d.kind != control::DeviceKind::Robot) continue;
    ++robots;
    simulated += d.simulated ? 1 : 0;
  }
  if (simulated == robots) return "streaming to " + std::to_string(robots) + " simulated robots";
  return "streaming to " + std::to_string(robots) + " robots (" + std::to_string(simulated) + " simulated)";
}

// ---- OfflineSetUpModel ----------------------------------------------------------------------------------

OfflineSetUpModel::OfflineSetUpModel(const model::SetUp& setup, const std::vector<ConsolePlacement>& console)
    : setup_(setup) {
  for (const model::Track& t : setup_.tracks) tracks_[t.id] = TrackState{t.home, t.home, {}};
  for (const ConsolePlacement& p : console) {
    // At rest in the middle of the device's workspace (the simulated device's own rest pose).
    PhantomState s;
    s.name = p.device;
    s.basis_T_p = p.basis_T_p;
    s.peak_force_n = p.geometry.max_force_n;
    s.stylus.pose = kinematics::translation(hal::defaultWorkspaceCenter(p.geometry));
    phantoms_.push_back(s);
  }
}

TrackState& OfflineSetUpModel::state(int track_id) {
  const auto it = tracks_.find(track_id);
  if (it == tracks_.end()) throw std::out_of_range(unknownTrack(track_id));
  return it->second;
}

TrackState OfflineSetUpModel::track(int track_id) const {
  const auto it = tracks_.find(track_id);
  if (it == tracks_.end()) throw std::out_of_range(unknownTrack(track_id));
  return it->second;
}

void OfflineSetUpModel::command(int track_id, const kinematics::Joints& q) {
  TrackState& s = state(track_id);
  if (!servos_) return;
  s.commanded = s.measured = clampToLimits(setup_.track(track_id), q);
}

void OfflineSetUpModel::commandInstrument(int track_id, const hal::InstrumentServos& q) {
  state(track_id).instrument = q;
}

void OfflineSetUpModel::setPhantomForce(std::size_t index, const kinematics::Vector3& force_N) {
  phantoms_.at(index).force_N = force_N;
}

}  // namespace aramis::gui
