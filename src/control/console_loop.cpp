#include "aramis/control/console_loop.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "aramis/control/control_unit.hpp"
#include "aramis/control/teleop_link.hpp"
#include "aramis/teleop/script_player.hpp"

namespace aramis::control {

namespace {

kinematics::Transform stylusPose(const PhantomSample& s) {
  Eigen::Matrix4d m;
  std::memcpy(m.data(), s.pose.data(), sizeof(double) * 16);
  kinematics::Transform t = kinematics::Transform::Identity();
  t.matrix() = m;
  return t;
}

int phantomIndex(const ControlUnit& unit, const std::string& master) {
  for (std::size_t i = 0; i < unit.phantomCount(); ++i)
    if (unit.phantomName(i) == master) return static_cast<int>(i);
  return -1;
}

}  // namespace

ConsoleLoop::ConsoleLoop(teleop::TeleopSession& session, TeleopLink& link, ControlUnit& unit,
                         const std::vector<const hal::FootPedals*>& pedals, ConsoleLoopOptions options)
    : session_(session), link_(link), unit_(unit), options_(std::move(options)) {
  const teleop::Program& program = session.program();
  for (const teleop::MasterConnection& c : program.connections) {
    const int index = phantomIndex(unit, c.master);
    if (index < 0)
      throw std::invalid_argument("program '" + program.name + "' connects " + c.master +
                                  ", which the running unit lacks (set-up key links.phantoms)");
    phantom_of_master_.push_back(index);
  }
  for (int r = 0; r < teleop::kPedalRoles; ++r) {
    const std::string name = program.pedal(teleop::toString(static_cast<teleop::PedalRole>(r)));
    if (name.empty()) continue;
    for (const hal::FootPedals* p : pedals) {
      if (!p) continue;
      const std::vector<std::string> names = p->names();
      if (std::find(names.begin(), names.end(), name) != names.end())
        pedal_sources_[static_cast<std::size_t>(r)].push_back({p, name});
    }
  }
  if (!(options_.period.count() > 0)) throw std::invalid_argument("console loop: the period must be positive");
}

ConsoleLoop::~ConsoleLoop() { stop(); }

void ConsoleLoop::start() {
  if (thread_.joinable()) return;
  if (session_.phase() != teleop::SessionPhase::Idle)
    throw std::logic_error("console loop: the session must be idle at the start");
  session_.start(0.0);
  thread_ = std::thread([this] { serve(); });
}

void ConsoleLoop::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

ConsoleSnapshot ConsoleLoop::snapshot() const {
  const std::lock_guard<std::mutex> lock(snapshot_mutex_);
  return snapshot_;
}

void ConsoleLoop::offerSkill(std::uint32_t request, std::shared_ptr<const teleop::SkillPlan> plan) {
  const std::lock_guard<std::mutex> lock(skill_mutex_);
  skill_mail_ = {true, true, false, request, std::move(plan)};
}

void ConsoleLoop::refuseSkill(std::uint32_t request) {
  const std::lock_guard<std::mutex> lock(skill_mutex_);
  skill_mail_ = {true, false, false, request, nullptr};
}

void ConsoleLoop::cancelSkill() {
  const std::lock_guard<std::mutex> lock(skill_mutex_);
  skill_mail_ = {true, false, true, 0, nullptr};
}

// The loop never waits for the skill's thread: a message being written is taken in a later cycle.
void ConsoleLoop::deliverSkillMail() {
  std::unique_lock<std::mutex> lock(skill_mutex_, std::try_to_lock);
  if (!lock.owns_lock() || !skill_mail_.pending) return;
  SkillMail mail = std::move(skill_mail_);
  skill_mail_ = {};
  lock.unlock();
  if (mail.cancel)
    session_.cancelSkill();
  else if (mail.offer)
    (void)session_.offerSkill(mail.request, std::move(mail.plan));
  else
    session_.refuseSkill(mail.request);
}

void ConsoleLoop::readPedals(teleop::ConsoleInput& in) {
  for (std::size_t r = 0; r < pedal_sources_.size(); ++r)
    for (const PedalSource& s : pedal_sources_[r]) in.pedals[r] = in.pedals[r] || s.pedals->pressed(s.name);
  if (estop_.load(std::memory_order_acquire)) in.pedals[teleop::kEstop] = true;
  // Stop: a press of the startstop pedal while operating (a release first when it is held).
  if (retract_.load(std::memory_order_acquire) && session_.phase() == teleop::SessionPhase::Operating)
    in.pedals[teleop::kStartStop] = !last_startstop_;
  last_startstop_ = in.pedals[teleop::kStartStop];
}

// The console at session time t: the newest sample of every master (the last one holds while none is new) and
// the pedals; `newest_stamp_ns` is when the newest of the samples used was published.
teleop::ConsoleInput ConsoleLoop::input(double t, std::int64_t& newest_stamp_ns) {
  teleop::ConsoleInput in;
  in.t_s = t;
  in.activity = activity_.load(std::memory_order_relaxed);
  newest_stamp_ns = 0;
  for (std::size_t m = 0; m < phantom_of_master_.size(); ++m) {
    const PhantomSample s = unit_.phantom(static_cast<std::size_t>(phantom_of_master_[m]));
    if (s.published_ns == 0) continue;  // the PHANToM thread has not served a frame yet
    in.masters[m] = {true, stylusPose(s), s.button};
    if (s.frame != last_frame_[m]) newest_stamp_ns = std::max(newest_stamp_ns, s.published_ns);
    last_frame_[m] = s.frame;
  }
  readPedals(in);
  // A running skill needs the measured forces for its releases, whatever the program's "measure forces" says.
  const bool skill = session_.last().skill.state == teleop::SkillState::Running;
  if ((session_.program().options.measure_forces || skill) && link_.forces()) link_.takeForces(in);
  return in;
}

void ConsoleLoop::publish(const teleop::TeleopOutput& out, const teleop::ConsoleInput& in) {
  std::unique_lock<std::mutex> lock(snapshot_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // a reader is copying: the next cycle publishes
  snapshot_.out = out;
  snapshot_.masters = in.masters;
  snapshot_.pedals = in.pedals;
  snapshot_.gauge_force_n = in.gauge_force_n;
  snapshot_.cycles = cycles_;
}

void ConsoleLoop::record(const teleop::TeleopOutput& out, const teleop::ConsoleInput& in) {
  if (!(options_.record_every_s > 0.0) || out.phase != teleop::SessionPhase::Operating) return;
  if (out.t_s + 1e-9 < next_row_s_) return;
  next_row_s_ = out.t_s + options_.record_every_s;
  teleop::appendCycle(out, in, run_, run_activity_);
}

void ConsoleLoop::serve() {
  if (options_.realtime) requestFifo(options_.priority, "console", options_.log);
  PeriodicTimer timer(options_.period);
  const std::int64_t t0 = monotonicNs();
  bool first = true;
  while (!stop_.load(std::memory_order_acquire)) {
    const auto elapsed = timer.wait();
    if (!first) periods_.add(elapsed);
    first = false;
    try {
      cycle(t0);
    } catch (const std::exception& e) {  // a device or source that fails: the safe state, not a dead thread
      unit_.emergencyStop(std::string("console loop: ") + e.what());
      ended_.store(true, std::memory_order_release);
      break;
    }
  }
  for (std::size_t m = 0; m < phantom_of_master_.size(); ++m)
    unit_.setForce(static_cast<std::size_t>(phantom_of_master_[m]), kinematics::Vector3::Zero());
}

void ConsoleLoop::cycle(std::int64_t t0) {
  const int feedback = feedback_.exchange(-1, std::memory_order_acq_rel);
  if (feedback >= 0) session_.setForceFeedback(feedback == 1);
  const int contacts = contacts_.exchange(-1, std::memory_order_acq_rel);
  if (contacts >= 0) session_.setVirtualContacts(contacts == 1);
  deliverSkillMail();
  std::int64_t stamp = 0;
  const teleop::ConsoleInput in = input(1e-9 * static_cast<double>(monotonicNs() - t0), stamp);
  const teleop::TeleopOutput& stepped = session_.step(in);
  if (unit_.instrumentContactsAllowed() != stepped.skill.instrument_contacts)
    unit_.allowInstrumentContacts(stepped.skill.instrument_contacts);  // before the cycle's commands go out
  const teleop::TeleopOutput& out = link_.command(stepped);
  const std::int64_t done = monotonicNs();
  bool drives = false;
  for (const teleop::TrackCommand& tc : out.tracks) drives = drives || tc.driven;
  if (drives && stamp > 0) latency_.add(std::chrono::nanoseconds(done - stamp));
  for (std::size_t m = 0; m < phantom_of_master_.size(); ++m)
    unit_.setForce(static_cast<std::size_t>(phantom_of_master_[m]), out.master_force_n[m]);
  ++cycles_;
  if (out.flags.collision_blocked) ++blocked_;
  record(out, in);
  publish(out, in);
  started_ = started_ || out.phase != teleop::SessionPhase::Idle;
  if ((started_ && out.phase == teleop::SessionPhase::Idle) || out.phase == teleop::SessionPhase::Stopped)
    ended_.store(true, std::memory_order_release);
}

}  // namespace aramis::control
