#include "simulated_setup_model.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "aramis/control/control_unit.hpp"
#include "aramis/control/link_settings.hpp"
#include "aramis/control/simulated_setup.hpp"
#include "aramis/hal/phantom_factory.hpp"
#include "aramis/hal/simulated_instrument.hpp"
#include "aramis/hal/simulated_phantom.hpp"
#include "aramis/model/config_error.hpp"

namespace aramis::gui {

namespace {

std::string unknownTrack(int track_id) { return "the set-up has no track " + std::to_string(track_id); }

kin::Joints toJoints(const control::JointArray& a) {
  kin::Joints q;
  for (int j = 0; j < kin::kRobotDof; ++j) q[j] = a[static_cast<std::size_t>(j)];
  return q;
}

kin::Transform poseOf(const std::array<double, 16>& m) {
  kin::Transform t = kin::Transform::Identity();
  for (std::size_t k = 0; k < m.size(); ++k) t.matrix()(static_cast<int>(k % 4), static_cast<int>(k / 4)) = m[k];
  return t;
}

kin::Joints clampToLimits(const Track& t, const kin::Joints& q) {
  kin::Joints out = q;
  for (int j = 0; j < kin::kRobotDof; ++j) {
    const kin::JointLimits& l = t.robot.chain.limits(j);
    out[j] = std::clamp(q[j], l.min_rad, l.max_rad);
  }
  return out;
}

}  // namespace

SimulatedSetupModel::SimulatedSetupModel(const SetUp& setup, const std::vector<ConsolePlacement>& console)
    : setup_(setup), console_(console), forces_(console.size(), kin::Vector3::Zero()) {
  start({});
}

SimulatedSetupModel::~SimulatedSetupModel() { stop(); }

void SimulatedSetupModel::start(const std::map<int, kin::Joints>& initial) {
  // Addresses, ports and rates from the set-up's link settings (docs/formats/setup.md); every simulator they name
  // (robot controllers, the amplifier and the force forwarder) is started by control::SimulatedSetUp.
  const control::LinkSettings links = control::LinkSettings::load(setup_);
  control::ControlUnitOptions options;
  options.realtime = false;     // a desktop process: normal scheduling, no SCHED_FIFO warnings
  options.lock_memory = false;  // and no mlockall of the whole Qt/GL process
  auto unit = std::make_unique<control::ControlUnit>(setup_, links.unitOptions(options));
  control::SimulatedSetUpOptions sim_options;
  sim_options.initial = initial;
  auto robots = std::make_unique<control::SimulatedSetUp>(*unit, links, sim_options);
  for (const Track& t : setup_.tracks)
    unit->attachInstrument(t.id, std::make_unique<hal::SimulatedInstrument>(t.instrument));
  for (const ConsolePlacement& p : console_) {
    auto device = hal::makePhantomDevice(resolveModel("devices", p.device));
    device->open();
    unit->attachPhantom(std::move(device));
  }
  unit->useCollisionGate();
  unit->start();
  robots->waitReady();
  unit_ = std::move(unit);
  robots_ = std::move(robots);
}

void SimulatedSetupModel::stop() {
  if (!unit_) return;
  for (const Track& t : setup_.tracks) last_[t.id] = toJoints(unit_->robot(t.id).measured);
  unit_->stop();
  robots_->servosOff();
  robots_.reset();  // the simulator processes end before the unit that holds their links
  unit_.reset();
}

void SimulatedSetupModel::setServos(bool on) {
  if (on == servosOn()) return;
  stop();  // also after an emergency stop: the halted unit is replaced
  if (on) start(last_);
}

bool SimulatedSetupModel::servosOn() const { return unit_ != nullptr && !unit_->emergencyStopped(); }

TrackState SimulatedSetupModel::track(int track_id) const {
  const Track& t = setup_.track(track_id);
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

void SimulatedSetupModel::command(int track_id, const kin::Joints& q) {
  const Track& t = setup_.track(track_id);
  if (unit_ && !unit_->emergencyStopped()) unit_->command(t.id, clampToLimits(t, q));
}

void SimulatedSetupModel::commandInstrument(int track_id, const hal::InstrumentJoints& q) {
  setup_.track(track_id);
  if (!unit_) return;
  if (unit_->instrument(track_id) && !unit_->emergencyStopped()) unit_->commandInstrument(track_id, q);
}

PhantomState SimulatedSetupModel::phantom(std::size_t index) const {
  PhantomState s;
  s.name = console_.at(index).device;
  s.basis_T_p = console_.at(index).basis_T_p;
  s.force_N = forces_.at(index);
  s.peak_force_n = console_.at(index).geometry.max_force_n;
  if (!unit_ || index >= unit_->phantomCount()) return s;
  const control::PhantomSample p = unit_->phantom(index);
  s.stylus.t_s = p.t_s;
  s.stylus.pose = poseOf(p.pose);
  s.stylus.joints_rad = kin::Vector3(p.joints_rad[0], p.joints_rad[1], p.joints_rad[2]);
  s.stylus.button = p.button;
  s.stylus.in_inkwell = p.in_inkwell;
  s.stylus.frame = p.frame;
  return s;
}

void SimulatedSetupModel::setPhantomForce(std::size_t index, const kin::Vector3& force_N) {
  forces_.at(index) = force_N;
  if (unit_ && index < unit_->phantomCount()) unit_->setForce(index, force_N);
}

std::string SimulatedSetupModel::status() const {
  if (!unit_) return "servos off";
  if (unit_->emergencyStopped()) return "stopped: " + unit_->stopReason();
  return "streaming to " + std::to_string(setup_.tracks.size()) + " simulated robots";
}

// ---- OfflineSetupModel ----------------------------------------------------------------------------------

OfflineSetupModel::OfflineSetupModel(const SetUp& setup, const std::vector<ConsolePlacement>& console) : setup_(setup) {
  for (const Track& t : setup_.tracks) tracks_[t.id] = TrackState{t.home, t.home, {}};
  for (const ConsolePlacement& p : console) {
    // At rest in the middle of the device's workspace (the simulated device's own rest pose).
    PhantomState s;
    s.name = p.device;
    s.basis_T_p = p.basis_T_p;
    s.peak_force_n = p.geometry.max_force_n;
    s.stylus.pose = kin::translation(hal::defaultWorkspaceCenter(p.geometry));
    phantoms_.push_back(s);
  }
}

TrackState& OfflineSetupModel::state(int track_id) {
  const auto it = tracks_.find(track_id);
  if (it == tracks_.end()) throw std::out_of_range(unknownTrack(track_id));
  return it->second;
}

TrackState OfflineSetupModel::track(int track_id) const {
  const auto it = tracks_.find(track_id);
  if (it == tracks_.end()) throw std::out_of_range(unknownTrack(track_id));
  return it->second;
}

void OfflineSetupModel::command(int track_id, const kin::Joints& q) {
  TrackState& s = state(track_id);
  if (!servos_) return;
  s.commanded = s.measured = clampToLimits(setup_.track(track_id), q);
}

void OfflineSetupModel::commandInstrument(int track_id, const hal::InstrumentJoints& q) {
  state(track_id).instrument = q;
}

void OfflineSetupModel::setPhantomForce(std::size_t index, const kin::Vector3& force_N) {
  phantoms_.at(index).force_N = force_N;
}

}  // namespace aramis::gui
