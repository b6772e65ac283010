#include "aramis/control/teleop_link.hpp"

#include "aramis/control/launcher.hpp"
#include "aramis/teleop/script_player.hpp"

namespace aramis::control {

TeleopLink::TeleopLink(const model::SetUp& setup, TeleopLinkOptions options)
    : links_(std::make_unique<LinkSettings>(LinkSettings::load(setup))),
      owned_(std::make_unique<ControlUnit>(setup, links_->unitOptions())),
      unit_(owned_.get()),
      robots_(options.robots) {
  if (options.simulated) links_->simulateAll();
  LaunchOptions lo;
  lo.initial = options.initial;
  lo.robots = options.robots;
  lo.forces = options.forces;
  lo.force_profile = options.force_profile;
  lo.masters = options.masters;  // without: the session's masters and pedals are its script's
  lo.pedals = options.pedals;
  lo.instruments = false;
  launcher_ = std::make_unique<Launcher>(setup, *links_, lo);
  launcher_->connectAll();
  launcher_->servosOn();
  launcher_->attach(*unit_);
  for (auto& device : options.phantoms) {
    device->open();
    unit_->attachPhantom(std::move(device));
  }
  forces_ = launcher_->forces();
  if (robots_) {
    unit_->useCollisionGate();
    if (options.recorder) unit_->attachRecorder(std::move(options.recorder));
  }
  unit_->start();
  launcher_->waitReady();
  if (robots_) launcher_->requireStartPosture(options.initial, options.start_tolerance_deg);
  bindKinematics();
}

TeleopLink::TeleopLink(ControlUnit& unit, bool robots)
    : unit_(&unit), robots_(robots), forces_(unit.forceSensor() != nullptr) {
  bindKinematics();
}

TeleopLink::~TeleopLink() {
  launcher_.reset();  // stops the owned unit, servos off, links closed, simulators ended
}

void TeleopLink::bindKinematics() {
  for (const model::Track& t : unit_->setup().tracks) kinematics_.emplace(t.id, t.kinematics());
}

bool TeleopLink::forces() const { return forces_; }

void TeleopLink::takeForces(teleop::ConsoleInput& in) const {
  if (!forces_) return;
  for (std::size_t i = 0; i < in.gauge_force_n.size(); ++i)
    in.gauge_force_n[i] = unit_->feedbackForce(static_cast<int>(i) + 1);
}

void TeleopLink::sampleRun(double from_s, double every_s) {
  run_from_s_ = from_s;
  run_every_s_ = every_s;
  next_row_s_ = -1e300;
}

const teleop::TeleopOutput& TeleopLink::command(const teleop::TeleopOutput& out) {
  if (out.flags.reset_force_offsets) unit_->resetForceOffsets();
  unit_->setActivity(out.activity);
  const teleop::TeleopOutput* done = &out;
  if (robots_) {
    if (out.flags.estop) unit_->emergencyStop(kPedalReason);
    // Every command leaves first; then the measured joints are read back.
    if (!unit_->emergencyStopped())
      for (std::size_t i = 0; i < out.tracks.size(); ++i)
        if (out.tracks[i].present) {
          unit_->command(static_cast<int>(i) + 1, out.tracks[i].joints.robot);
          unit_->setGrip(static_cast<int>(i) + 1, out.tracks[i].grip);
        }
    measured_ = out;
    for (std::size_t i = 0; i < out.tracks.size(); ++i) {
      if (!out.tracks[i].present) continue;
      const int id = static_cast<int>(i) + 1;
      const RobotSample r = unit_->robot(id);
      teleop::TrackCommand& m = measured_.tracks[i];
      for (int k = 0; k < kinematics::kRobotDof; ++k) m.joints.robot[k] = r.measured[static_cast<std::size_t>(k)];
      m.basis_T_tip = kinematics_.at(id).tipPose(m.joints);
    }
    done = &measured_;
  }
  if (out.t_s >= run_from_s_ - 1e-9 && out.t_s + 1e-9 >= next_row_s_) {
    next_row_s_ = out.t_s + run_every_s_ - 1e-9;
    teleop::appendToRecording(*done, run_);
    if (forces_) addMeasuredForces(*done);
  }
  return *done;
}

// The rows just appended get each instrument's measured force (times its feedback gain, as the store's samples
// have it), turned from the gauge frame G into the basis frame as format 1 has it: f_0 = basis_R_G f_G.
void TeleopLink::addMeasuredForces(const teleop::TeleopOutput& done) {
  for (std::size_t i = 0; i < done.tracks.size(); ++i) {
    const teleop::TrackCommand& tc = done.tracks[i];
    const int id = static_cast<int>(i) + 1;
    if (!tc.present || run_.tracks[id].empty()) continue;
    run_.tracks[id].back().force = basisForce(kinematics_.at(id), tc.joints, unit_->force(id));
  }
}

void TeleopLink::stop() {
  if (owned_) owned_->stop();
}

bool TeleopLink::linkLost() const { return unit_->emergencyStopped() && unit_->stopReason() != kPedalReason; }

}  // namespace aramis::control
