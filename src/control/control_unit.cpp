#include "aramis/control/control_unit.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <stdexcept>

#include "aramis/hal/posix_io.hpp"
#include "aramis/kinematics/trocar.hpp"

namespace aramis::control {

namespace {

JointArray toArray(const kinematics::Joints& q) {
  JointArray a{};
  for (int i = 0; i < kinematics::kRobotDof; ++i) a[static_cast<std::size_t>(i)] = q[i];
  return a;
}

kinematics::Joints toJoints(const JointArray& a) {
  kinematics::Joints q;
  for (int i = 0; i < kinematics::kRobotDof; ++i) q[i] = a[static_cast<std::size_t>(i)];
  return q;
}

InstrumentArray servoArray(const hal::InstrumentServos& q) {
  return {q.shaft_roll_rad, q.wrist_rad, q.finger1_rad, q.finger2_rad};
}

hal::InstrumentServos servoOf(const InstrumentArray& a) { return {a[0], a[1], a[2], a[3]}; }

// Each servo joint within its range of the description (docs/formats/instrument.md; the mapping of
// hal/simulated_instrument.hpp); no wrist: wrist and fingers 0; a non-finite value: the range's nearest end to 0.
InstrumentArray withinRanges(const model::InstrumentDescription& d, InstrumentArray q) {
  const kinematics::InstrumentGeometry& g = d.geometry;
  const auto in = [](double v, const kinematics::JointLimits& l) {
    return std::clamp(std::isfinite(v) ? v : 0.0, l.min_rad, l.max_rad);
  };
  q[0] = in(q[0], g.roll);
  for (std::size_t k = 1; k < 4; ++k) q[k] = d.has_wrist ? in(q[k], k == 1 ? g.pitch : g.yaw) : 0.0;
  return q;
}

}  // namespace

// ---- CollisionGate ----

namespace {
collision::CollisionRules withWristContacts(collision::CollisionRules rules) {
  rules.instrument_wrist_contacts = true;
  return rules;
}
}  // namespace

CollisionGate::CollisionGate(const model::SetUp& setup, const collision::CollisionRules& rules)
    : model_(setup, rules), contacts_model_(setup, withWristContacts(rules)) {
  model_.check(model_.homeJoints(), report_);  // sizes the report's storage before the loop
}

std::string CollisionGate::check(const collision::TrackJoints& commanded) {
  collision::SetUpCollisionModel& model = contacts_ ? contacts_model_ : model_;
  if (!model.collides(commanded)) return {};
  model.check(commanded, report_);
  if (!report_.collision()) return {};
  const auto& p = report_.pairs.front();
  return "predicted collision " + model.partName(p.a) + " / " + model.partName(p.b);
}

// ---- slots ----

struct ControlUnit::Playback {
  std::shared_ptr<const trajectory::JointTrajectory> trajectory;
  std::uint64_t id = 0;
};

// What one robot thread knows of its playback: the trajectory taken up, the command cycle it started at, and the
// last command() it had seen then (older commands are not taken up again after the playback).
struct ControlUnit::PlayState {
  const Playback* current = nullptr;
  std::uint64_t origin = 0;
  std::uint64_t command_seq = 0;
  JointCommand command;
  std::uint64_t instrument_seq = 0;  // the same for commandInstrument()
  InstrumentCommand instrument_command;
  kinematics::InstrumentJoints instrument;  // this tick's instrument set-point of the trajectory
  std::uint64_t length = 0;            // index of the last set-point: the trajectory's duration in controller cycles
  std::uint64_t cycle = 0, index = 0;  // this tick's set-point: its command cycle and index since the origin
};

struct ControlUnit::RobotSlot {
  int track = 0;
  std::unique_ptr<hal::Robot> robot;
  concurrency::Seqlock<JointCommand> command;
  std::atomic<std::uint64_t> command_seq{0};
  std::atomic<const Playback*> playback{nullptr};  // what the robot thread plays; owned by playbacks_
  hal::Instrument* instrument = nullptr;           // the track's instrument (owned by instruments_), set at start()
  concurrency::Seqlock<InstrumentCommand> instrument_command;
  std::atomic<std::uint64_t> instrument_seq{0};
  concurrency::Seqlock<RobotSample> sample;
  PeriodHistogram periods;
  std::unique_ptr<CycleGate> gate;
  std::chrono::nanoseconds period{};
  std::thread thread;
  std::atomic<bool> halted{false};
  std::atomic<double> grip{0.0};                          // the commanded grip, for the recording
  storage::Recorder::Producer* producer = nullptr;        // this thread's recorder hand-off (nullptr: not recorded)
  std::unique_ptr<kinematics::ArmKinematics> kinematics;  // tip pose of the recorded samples
};

struct ControlUnit::PhantomSlot {
  std::unique_ptr<hal::PhantomDevice> device;
  concurrency::Seqlock<ForceCommand> force;
  concurrency::Seqlock<PhantomSample> sample;
  PeriodHistogram periods;
  std::thread thread;
};

ControlUnit::ControlUnit(model::SetUp setup, ControlUnitOptions options)
    : setup_(std::move(setup)),
      options_(std::move(options)),
      forces_(std::make_unique<concurrency::Seqlock<ForceSample>[]>(kForceInstruments + 1)) {
  if (!options_.log) options_.log = [](const std::string& line) { std::cerr << "aramis: " << line << std::endl; };
}

ControlUnit::~ControlUnit() { stop(); }

void ControlUnit::log(const std::string& line) const { options_.log(line); }

void ControlUnit::attachRobot(int track, std::unique_ptr<hal::Robot> robot) {
  if (started_) throw std::logic_error("ControlUnit::attachRobot after start()");
  setup_.track(track);  // throws ConfigError for a track the set-up lacks
  for (const auto& s : robots_)
    if (s->track == track) throw std::invalid_argument("track " + std::to_string(track) + " already has a robot");
  auto s = std::make_unique<RobotSlot>();
  s->track = track;
  s->robot = std::move(robot);
  robots_.push_back(std::move(s));
}

void ControlUnit::attachPhantom(std::unique_ptr<hal::PhantomDevice> device) {
  if (started_) throw std::logic_error("ControlUnit::attachPhantom after start()");
  auto s = std::make_unique<PhantomSlot>();
  s->device = std::move(device);
  phantoms_.push_back(std::move(s));
}

void ControlUnit::attachInstrument(int track, std::unique_ptr<hal::Instrument> instrument) {
  if (started_) throw std::logic_error("ControlUnit::attachInstrument after start()");
  setup_.track(track);
  if (this->instrument(track))
    throw std::invalid_argument("track " + std::to_string(track) + " already has an instrument");
  instruments_.emplace_back(track, std::move(instrument));
}

hal::Instrument* ControlUnit::instrument(int track) const {
  for (const auto& [t, i] : instruments_)
    if (t == track) return i.get();
  return nullptr;
}

void ControlUnit::attachForceSensor(std::unique_ptr<hal::ForceSensor> sensor, ForceLinkOptions options) {
  if (started_) throw std::logic_error("ControlUnit::attachForceSensor after start()");
  if (force_sensor_) throw std::invalid_argument("the ControlUnit already has a force sensor");
  if (!(options.silence_s > 0.0) || !(options.fade_s > 0.0) || options.period.count() <= 0)
    throw std::invalid_argument("force link: period, silence_s and fade_s must be positive");
  force_sensor_ = std::move(sensor);
  force_options_ = options;
}

void ControlUnit::attachRecorder(std::unique_ptr<storage::Recorder> recorder) {
  if (started_) throw std::logic_error("ControlUnit::attachRecorder after start()");
  recorder_ = std::move(recorder);
}

void ControlUnit::setGate(GateFactory factory) {
  if (started_) throw std::logic_error("ControlUnit::setGate after start()");
  gate_factory_ = std::move(factory);
}

void ControlUnit::useCollisionGate(const collision::CollisionRules& rules) {
  const model::SetUp* s = &setup_;
  setGate([s, rules] { return std::make_unique<CollisionGate>(*s, rules); });
}

ControlUnit::RobotSlot& ControlUnit::slot(int track) const {
  for (const auto& s : robots_)
    if (s->track == track) return *s;
  throw std::invalid_argument("no robot on track " + std::to_string(track));
}

hal::Robot& ControlUnit::link(int track) { return *slot(track).robot; }

void ControlUnit::setGrip(int track, double grip) { slot(track).grip.store(grip, std::memory_order_relaxed); }

std::vector<int> ControlUnit::tracks() const {
  std::vector<int> t;
  for (const auto& s : robots_) t.push_back(s->track);
  return t;
}

void ControlUnit::start() {
  if (started_) throw std::logic_error("ControlUnit::start twice");
  started_ = true;
  if (options_.lock_memory) lockMemory(options_.log);
  for (auto& s : robots_) {
    s->period =
        options_.robot_period.count() > 0 ? options_.robot_period : robotThreadPeriod(s->robot->controllerCycle());
    if (gate_factory_) s->gate = gate_factory_();
    s->instrument = instrument(s->track);
    if (recorder_) {
      try {
        s->producer = &recorder_->producer(s->track);
        s->kinematics = std::make_unique<kinematics::ArmKinematics>(setup_.track(s->track).kinematics());
      } catch (const std::out_of_range&) {
        s->producer = nullptr;  // the recorder does not record this track
      }
    }
    RobotSample initial;
    initial.commanded = toArray(setup_.track(s->track).home);
    initial.measured = initial.commanded;
    initial.has_instrument = s->instrument != nullptr;
    s->sample.store(initial);
  }
  for (auto& s : robots_) s->thread = std::thread([this, p = s.get()] { robotLoop(*p); });
  for (auto& s : phantoms_) s->thread = std::thread([this, p = s.get()] { phantomLoop(*p); });
  if (force_sensor_) force_thread_ = std::thread([this] { forceLoop(); });
}

void ControlUnit::stop() {
  stop_.store(true, std::memory_order_release);
  for (auto& s : robots_)
    if (s->thread.joinable()) s->thread.join();
  for (auto& s : phantoms_)
    if (s->thread.joinable()) s->thread.join();
  if (force_thread_.joinable()) force_thread_.join();
  if (recorder_) recorder_->stop();  // every producer has stopped: drain and end the session
  const std::lock_guard<std::mutex> lock(playback_mutex_);
  for (auto& s : robots_) s->playback.store(nullptr, std::memory_order_release);
  playbacks_.clear();  // the loops ended: no thread reads them any more
}

void ControlUnit::waitRobotsHalted() {
  for (auto& s : robots_)
    if (s->thread.joinable()) s->thread.join();
}

void ControlUnit::emergencyStop(std::string_view reason) noexcept {
  bool expected = false;
  if (!estop_.compare_exchange_strong(expected, true, std::memory_order_acq_rel)) return;
  const std::size_t n = std::min(reason.size(), reason_.size() - 1);
  std::memcpy(reason_.data(), reason.data(), n);
  reason_[n] = '\0';
  reason_ready_.store(true, std::memory_order_release);
}

std::string ControlUnit::stopReason() const {
  if (!reason_ready_.load(std::memory_order_acquire)) return {};
  return std::string(reason_.data());
}

void ControlUnit::command(int track, const kinematics::Joints& q) {
  RobotSlot& s = slot(track);
  s.command.store({toArray(q), s.command_seq.fetch_add(1, std::memory_order_relaxed) + 1, true});
}

void ControlUnit::commandInstrument(int track, const hal::InstrumentServos& q) {
  RobotSlot& s = slot(track);
  s.instrument_command.store({servoArray(q), s.instrument_seq.fetch_add(1, std::memory_order_relaxed) + 1, true});
}

std::uint64_t ControlUnit::play(std::shared_ptr<const trajectory::JointTrajectory> trajectory) {
  if (!trajectory || trajectory->cycles() == 0) throw std::invalid_argument("ControlUnit::play: an empty trajectory");
  std::vector<RobotSlot*> driven;
  for (int track = 1; track <= trajectory::kExecutorTracks; ++track)
    if (trajectory->drives(track)) driven.push_back(&slot(track));  // throws for a track without a robot
  if (driven.empty()) throw std::invalid_argument("ControlUnit::play: the trajectory drives no track");
  const std::lock_guard<std::mutex> lock(playback_mutex_);
  if (!started_ || stop_.load(std::memory_order_acquire))
    throw std::logic_error("ControlUnit::play while the unit is not running");
  auto p = std::make_unique<Playback>();
  p->trajectory = std::move(trajectory);
  p->id = ++playback_ids_;
  const Playback* raw = p.get();
  playbacks_.push_back(std::move(p));
  // Release: a robot thread that loads the pointer sees the trajectory it points to.
  for (RobotSlot* s : driven) s->playback.store(raw, std::memory_order_release);
  return raw->id;
}

void ControlUnit::cancelPlayback(std::uint64_t id) {
  const std::lock_guard<std::mutex> lock(playback_mutex_);
  for (auto& s : robots_) {
    const Playback* p = s->playback.load(std::memory_order_acquire);
    if (p && p->id == id) s->playback.store(nullptr, std::memory_order_release);  // play() holds the same lock
  }
}

RobotSample ControlUnit::robot(int track) const { return slot(track).sample.load(); }

void ControlUnit::setForce(std::size_t phantom, const kinematics::Vector3& f) {
  phantoms_.at(phantom)->force.store({{f.x(), f.y(), f.z()}});
}

PhantomSample ControlUnit::phantom(std::size_t index) const { return phantoms_.at(index)->sample.load(); }

std::string ControlUnit::phantomName(std::size_t index) const { return phantoms_.at(index)->device->name(); }

std::optional<kinematics::Vector3> ControlUnit::feedbackForce(int instrument) const {
  const ForceSample f = force(instrument);
  if (!(f.gain > 0.0)) return std::nullopt;
  return kinematics::Vector3(f.force_N[0], f.force_N[1], f.force_N[2]) * f.gain;
}

ForceSample ControlUnit::force(int instrument) const {
  if (instrument < 1 || instrument > kForceInstruments) return {};
  return forces_[static_cast<std::size_t>(instrument)].load();
}

PeriodSummary ControlUnit::robotPeriods(int track) const { return slot(track).periods.summary(); }
PeriodSummary ControlUnit::phantomPeriods(std::size_t index) const { return phantoms_.at(index)->periods.summary(); }
PeriodSummary ControlUnit::robotPeriodsAll() const {
  PeriodHistogram all;
  for (const auto& s : robots_) all.merge(s->periods);
  return all.summary();
}

PeriodSummary ControlUnit::phantomPeriodsAll() const {
  PeriodHistogram all;
  for (const auto& s : phantoms_) all.merge(s->periods);
  return all.summary();
}

std::string ControlUnit::sched() const { return not_fifo_.load() == 0 ? "fifo" : "other"; }

// ---- the robot thread ----

void ControlUnit::robotLoop(RobotSlot& s) {
  const std::string name = "robot-track" + std::to_string(s.track);
  if (!options_.realtime || !requestFifo(options_.robot_priority, name, options_.log)) not_fifo_.fetch_add(1);
  hal::Robot& robot = *s.robot;
  const model::RobotDescription& desc = robot.description();
  const double cycle_s = std::chrono::duration<double>(robot.controllerCycle()).count();
  RobotSample sample = s.sample.load();
  kinematics::Joints sent;
  try {
    robot.startRealTime();
    sent = robot.readJoints();
    if (s.instrument) sample.instrument_measured = sample.instrument_commanded = servoArray(s.instrument->read());
  } catch (const std::exception& e) {
    emergencyStop("track " + std::to_string(s.track) + ": " + e.what());
    robot.safeStop();
    s.halted.store(true, std::memory_order_release);
    return;
  }
  sample.measured = sample.commanded = toArray(sent);
  sample.running = true;
  sample.link = robot.state();
  s.sample.store(sample);

  // Other tracks not driven here stay at their home posture in the gate's view.
  collision::TrackJoints all{};
  for (const model::Track& t : setup_.tracks)
    if (t.id >= 1 && t.id <= collision::kMaxTracks) all[static_cast<std::size_t>(t.id - 1)].robot = t.home;

  const std::int64_t t0_ns = monotonicNs();
  PeriodicTimer timer(s.period);
  PlayState play;
  RobotSample other_sample;
  bool first = true;
  for (;;) {
    const auto elapsed = timer.wait();
    if (!first) s.periods.add(elapsed);
    first = false;
    if (estop_.load(std::memory_order_acquire)) {
      robot.safeStop();
      break;
    }
    if (stop_.load(std::memory_order_acquire)) {
      robot.stopRealTime();
      break;
    }
    // Target: the trajectory played or the latest command, held; limited to the joint limits and the speed limit
    // per controller cycle.
    kinematics::Joints q;
    try {
      q = target(s, play, sent, cycle_s, sample);
    } catch (const std::exception& e) {
      emergencyStop("track " + std::to_string(s.track) + ": " + e.what());
      robot.safeStop();
      break;
    }
    const InstrumentArray qi = s.instrument ? instrumentTarget(s, play, sample) : InstrumentArray{};
    for (int j = 0; j < kinematics::kRobotDof; ++j) {
      const kinematics::JointLimits& lim = desc.chain.limits(j);
      const double step = lim.max_speed_rad_s * cycle_s * options_.speed_margin;
      q[j] = std::clamp(q[j], lim.min_rad, lim.max_rad);
      q[j] = std::clamp(q[j], sent[j] - step, sent[j] + step);
    }
    if (s.gate && !gateAllows(s, q, qi, all, other_sample)) {
      robot.safeStop();
      break;
    }
    hal::CycleResult r;
    try {
      r = robot.tick(q);
    } catch (const std::exception& e) {
      emergencyStop("track " + std::to_string(s.track) + ": " + e.what());
      robot.safeStop();
      break;
    }
    if (r.sent) sent = q;
    if (r.sent && play.current) {
      sample.command_cycle = play.cycle;
      sample.playback_cycle = play.index;
      sample.playback_done = play.index >= play.length;
    }
    sample.measured = toArray(r.measured);
    sample.commanded = toArray(sent);
    ++sample.ticks;
    sample.controller_cycle = r.controller_cycle;
    sample.lost = r.lost;
    sample.late = r.late;
    sample.idle = r.idle;
    sample.link = robot.state();
    // The instrument gets its command with the robot command it was gated with.
    if (s.instrument && !driveInstrument(s, qi, r.sent, sample)) {
      robot.safeStop();
      break;
    }
    s.sample.store(sample);
    if (s.producer) record(s, sample, t0_ns);
  }
  sample.running = false;
  sample.link = robot.state();
  s.sample.store(sample);
  s.halted.store(true, std::memory_order_release);
  if (estop_.load(std::memory_order_acquire))
    log("track " + std::to_string(s.track) + " robot thread halted (central stop: " + stopReason() + ")");
}

// The set-point of this tick: the trajectory taken up (a new pointer is taken up here, at a tick, so a trajectory
// replaces another between two commands) sampled at the controller time of the cycle the command will be used in;
// else the latest command() (bounded read: a writer preempted mid-store only delays the new value a period), else
// the last command sent.
kinematics::Joints ControlUnit::target(RobotSlot& s, PlayState& play, const kinematics::Joints& sent, double cycle_s,
                                       RobotSample& sample) {
  s.command.tryLoad(play.command);
  const Playback* p = s.playback.load(std::memory_order_acquire);
  if (p != play.current) {
    play.current = p;
    play.command_seq = play.command.seq;
    play.instrument_seq = play.instrument_command.seq;
    if (p) {
      play.origin = s.robot->commandCycle();
      // 1e-9: a duration of whole controller cycles is not one cycle longer for its rounding.
      play.length = static_cast<std::uint64_t>(std::ceil(p->trajectory->duration() / cycle_s - 1e-9));
    }
    sample.playback_cycle = 0;
    sample.playback_length = play.length;
    sample.playback_done = false;
  }
  sample.playback = p ? p->id : 0;
  if (!p) {
    const JointCommand& c = play.command;
    return c.valid && c.seq > play.command_seq ? toJoints(c.q) : sent;
  }
  play.cycle = s.robot->commandCycle();
  play.index = play.cycle - play.origin;
  const kinematics::ArmJoints a = p->trajectory->at(s.track, static_cast<double>(play.index) * cycle_s);
  play.instrument = a.instrument;
  return a.robot;
}

// The instrument's set-point: the trajectory's instrument joints while one plays (the jaws keep their opening),
// else the latest commandInstrument() not older than the last playback, else the last command; within the ranges.
InstrumentArray ControlUnit::instrumentTarget(RobotSlot& s, PlayState& play, const RobotSample& sample) const {
  s.instrument_command.tryLoad(play.instrument_command);
  InstrumentArray qi = sample.instrument_commanded;
  if (play.current) {
    qi = servoArray(hal::servoJoints(play.instrument, 0.5 * (qi[2] - qi[3])));
  } else if (play.instrument_command.valid && play.instrument_command.seq > play.instrument_seq) {
    qi = play.instrument_command.q;
  }
  return withinRanges(s.instrument->description(), qi);
}

// The gate on the commanded joints of all tracks: this one's command (robot and instrument), the others' last sent
// commands, home for tracks without a link. false after it triggered the central stop.
bool ControlUnit::gateAllows(RobotSlot& s, const kinematics::Joints& q, const InstrumentArray& qi,
                             collision::TrackJoints& all, RobotSample& scratch) {
  for (const auto& other : robots_) {
    if (other->track < 1 || other->track > collision::kMaxTracks) continue;
    const auto i = static_cast<std::size_t>(other->track - 1);
    if (other.get() == &s) {
      all[i].robot = q;
      if (s.instrument) all[i].instrument = hal::armJoints(servoOf(qi));
    } else if (other->sample.tryLoad(scratch)) {
      all[i].robot = toJoints(scratch.commanded);
      if (scratch.has_instrument) all[i].instrument = hal::armJoints(servoOf(scratch.instrument_commanded));
    }
  }
  s.gate->allowInstrumentContacts(contacts_.load(std::memory_order_acquire));
  const std::string why = s.gate->check(all);
  if (why.empty()) return true;
  emergencyStop("track " + std::to_string(s.track) + ": " + why);
  return false;
}

// Writes the gated instrument command when the robot's went out, reads the instrument back. false after a failure
// of the instrument link triggered the central stop.
bool ControlUnit::driveInstrument(RobotSlot& s, const InstrumentArray& qi, bool write, RobotSample& sample) {
  try {
    if (write) {
      s.instrument->write(servoOf(qi));
      sample.instrument_commanded = qi;
    }
    sample.instrument_measured = servoArray(s.instrument->read());
  } catch (const std::exception& e) {
    emergencyStop("track " + std::to_string(s.track) + " instrument: " + e.what());
    return false;
  }
  return true;
}

kinematics::Vector3 basisForce(const kinematics::ArmKinematics& arm, const kinematics::ArmJoints& q,
                               const ForceSample& f) {
  const kinematics::Matrix3 basis_r_gauge =
      arm.trocar().instrumentFrames(arm.flangePose(q.robot), q.instrument)[0].linear();
  return kinematics::gaugeToBasis(basis_r_gauge, kinematics::Vector3(f.force_N[0], f.force_N[1], f.force_N[2])) *
         f.gain;
}

// One recorded sample per tick: measured robot and instrument joints and the tip pose from them, the track's force,
// the annotation.
void ControlUnit::record(RobotSlot& s, const RobotSample& sample, std::int64_t t0_ns) {
  storage::SampleRow row;
  row.t = static_cast<double>(monotonicNs() - t0_ns) * 1e-9;
  kinematics::ArmJoints q;
  q.robot = toJoints(sample.measured);
  row.has_joints = true;
  for (int j = 0; j < kinematics::kRobotDof; ++j) row.joints[j] = q.robot[j];
  if (sample.has_instrument) {
    q.instrument = hal::armJoints(servoOf(sample.instrument_measured));
    row.has_instrument = true;
    std::copy(sample.instrument_measured.begin(), sample.instrument_measured.end(), std::begin(row.instrument));
  }
  const kinematics::Transform tip = s.kinematics->tipPose(q);
  const kinematics::Quaternion r(tip.linear());
  const kinematics::Vector3& p = tip.translation();
  const double pose[7] = {p.x(), p.y(), p.z(), r.w(), r.x(), r.y(), r.z()};
  std::copy(std::begin(pose), std::end(pose), std::begin(row.pose));
  const ForceSample f = force(s.track);
  const kinematics::Vector3 f0 = basisForce(*s.kinematics, q, f);
  for (int i = 0; i < 3; ++i) row.force[i] = f0[i];
  row.switches = (f.valid ? 1U : 0U) | (estop_.load(std::memory_order_relaxed) ? 4U : 0U);
  row.activity = activity_.load(std::memory_order_relaxed);
  row.grip = s.grip.load(std::memory_order_relaxed);
  s.producer->push(row);
}

// ---- the force-acquisition thread ----

void ControlUnit::forceLoop() {
  if (!options_.realtime || !requestFifo(force_options_.priority, "force-acquisition", options_.log))
    not_fifo_.fetch_add(1);
  hal::ForceSensor& sensor = *force_sensor_;
  PeriodicTimer timer(force_options_.period);
  std::array<ForceSample, kForceInstruments + 1> state{};
  double last_valid_s = hal::monotonicSeconds();
  double last_s = last_valid_s;
  bool silent = false;
  while (!stop_.load(std::memory_order_acquire)) {
    timer.wait();
    if (force_reset_.exchange(false, std::memory_order_acq_rel)) {
      sensor.resetOffsets();
      force_resets_.fetch_add(1, std::memory_order_acq_rel);
    }
    try {
      sensor.poll();
    } catch (const std::exception& e) {
      log(std::string("force link: ") + e.what());
    }
    const double now = hal::monotonicSeconds();
    const double dt = now - last_s;
    last_s = now;
    bool any = false;
    for (int k = 1; k <= kForceInstruments; ++k) {
      ForceSample& f = state[static_cast<std::size_t>(k)];
      const std::optional<hal::ForceReading> r = sensor.latest(k);
      if (r) {
        any = true;
        f.force_N = {r->force_N.x(), r->force_N.y(), r->force_N.z()};
        f.t_s = r->t_s;
        f.seq = r->seq;
      }
      const double step = dt / force_options_.fade_s;
      f.gain = std::clamp(f.gain + (r ? step : -step), 0.0, 1.0);
      f.valid = r.has_value();
      forces_[static_cast<std::size_t>(k)].store(f);
    }
    if (any) last_valid_s = now;
    const bool now_silent = now - last_valid_s > force_options_.silence_s;
    if (now_silent != silent) {
      silent = now_silent;
      force_silent_.store(silent, std::memory_order_release);
      log(silent ? "force link silent for " + std::to_string(static_cast<int>(force_options_.silence_s * 1000)) +
                       " ms: forces invalid, force feedback fading out"
                 : std::string("force link back: forces valid, force feedback fading in"));
    }
  }
}

// ---- the PHANToM thread ----

void ControlUnit::phantomLoop(PhantomSlot& s) {
  const std::string name = "phantom-" + s.device->name();
  if (!options_.realtime || !requestFifo(options_.phantom_priority, name, options_.log)) not_fifo_.fetch_add(1);
  PeriodicTimer timer(options_.phantom_period);
  PhantomSample out;
  ForceCommand f;
  bool first = true;
  while (!stop_.load(std::memory_order_acquire)) {
    const auto elapsed = timer.wait();
    if (!first) s.periods.add(elapsed);
    first = false;
    s.force.tryLoad(f);
    // After the central stop the devices output no force.
    const kinematics::Vector3 force = estop_.load(std::memory_order_acquire)
                                          ? kinematics::Vector3::Zero()
                                          : kinematics::Vector3(f.force_N[0], f.force_N[1], f.force_N[2]);
    hal::StylusState st;
    try {
      st = s.device->servoFrame(force);
    } catch (const std::exception& e) {
      emergencyStop("PHANToM " + s.device->name() + ": " + e.what());
      break;
    }
    out.t_s = st.t_s;
    const Eigen::Matrix4d m = st.pose.matrix();
    std::memcpy(out.pose.data(), m.data(), sizeof(double) * 16);
    for (int i = 0; i < 3; ++i) out.joints_rad[static_cast<std::size_t>(i)] = st.joints_rad[i];
    out.button = st.button;
    out.in_inkwell = st.in_inkwell;
    out.frame = st.frame;
    out.published_ns = monotonicNs();
    s.sample.store(out);
  }
}

}  // namespace aramis::control
