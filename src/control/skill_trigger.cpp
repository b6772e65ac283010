#include "aramis/control/skill_trigger.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "aramis/control/console_loop.hpp"

namespace aramis::control {

namespace {

constexpr auto kSkillPoll = std::chrono::milliseconds(5);
constexpr int kSkillNice = 10;  // below the robot, PHANToM and console threads (and any process at nice 0)

// The calling thread (Linux: nice is per thread, and threads it creates inherit it) at a lower priority.
bool lowerThisThread(int nice) {
  const auto tid = static_cast<id_t>(::syscall(SYS_gettid));
  return ::setpriority(PRIO_PROCESS, tid, nice) == 0;
}

kinematics::Transform planTip(const io::TrajectorySample& s) {
  kinematics::Transform t = kinematics::Transform::Identity();
  t.linear() = s.orientation.normalized().toRotationMatrix();
  t.translation() = s.position;
  return t;
}

std::size_t planSampleAt(double t, double cycle, std::size_t samples) {
  const double i = std::round(std::max(0.0, t) / cycle);
  return std::min(static_cast<std::size_t>(i), samples - 1);
}

// A force tasklet that opens: its pull, the plan's own opening (the first sample open after a closed one) and the
// peak expected force before it. Nothing where the plan does not open within the tasklet.
std::optional<teleop::SkillRelease> releaseOf(const skill::InstantiatedPrimitive& p,
                                              const std::vector<io::TrajectorySample>& s, double cycle) {
  teleop::SkillRelease r;
  r.tasklet = p.id.str();
  r.begin = planSampleAt(p.t0, cycle, s.size());
  r.end = planSampleAt(p.t1, cycle, s.size());
  for (std::size_t i = r.begin + 1; i <= r.end; ++i) {
    if (!(s[i - 1].grip >= 0.5 && s[i].grip < 0.5)) continue;
    r.open = i;
    for (std::size_t k = r.begin; k < i; ++k) r.force_n = std::max(r.force_n, s[k].force.norm());
    return r;
  }
  return std::nullopt;
}

double planCycle(const std::vector<io::TrajectorySample>& s, int track) {
  if (s.size() < 2) throw std::invalid_argument("skill plan: track " + std::to_string(track) + " has < 2 samples");
  const double cycle = (s.back().t - s.front().t) / static_cast<double>(s.size() - 1);
  if (!(cycle > 0.0) || std::abs(s.front().t) > 1e-9)
    throw std::invalid_argument("skill plan: track " + std::to_string(track) + " is not sampled from t = 0");
  return cycle;
}

}  // namespace

teleop::SkillPlan skillPlan(const skill::SkillResult& result, const skill::Task& task,
                            const skill::InstantiationSettings& settings) {
  if (!result.ok) throw std::invalid_argument("skill plan: the instantiation refused: " + result.reason);
  teleop::SkillPlan plan;
  plan.task = task.name;
  plan.instrument_contacts = settings.instrument_contacts;
  for (const auto& [id, samples] : result.recording.tracks) {
    const double cycle = planCycle(samples, id);
    if (plan.cycle_s == 0.0) plan.cycle_s = cycle;
    teleop::SkillTrackPlan t;
    t.track = id;
    for (const io::TrajectorySample& s : samples) {
      t.tip.push_back(planTip(s));
      t.grip.push_back(s.grip);
    }
    for (const skill::InstantiatedPrimitive& p : result.primitives) {
      if (p.id.track != id || p.type != skill::TaskletType::kForce) continue;
      if (std::optional<teleop::SkillRelease> r = releaseOf(p, samples, plan.cycle_s)) t.releases.push_back(*r);
    }
    plan.tracks.push_back(std::move(t));
  }
  plan.validate();
  return plan;
}

model::Scene sceneAt(const SkillBinding& binding, const teleop::TeleopOutput& out) {
  model::Scene s;
  s.setup = binding.setup;
  for (const skill::TrackDef& t : binding.task.tracks) {
    if (t.id < 1 || t.id > teleop::kMaxTracks) continue;
    const teleop::TrackCommand& c = out.tracks[static_cast<std::size_t>(t.id - 1)];
    if (!c.present) continue;
    s.tracks[t.id] = {t.id, c.basis_T_tip, t.initial_grip != 0};
  }
  if (!s.tracks.empty()) s.thread_end_mm = s.tracks.rbegin()->second.basis_T_tip.translation();
  s.obstacles = binding.obstacles;
  return s;
}

SkillTrigger::SkillTrigger(ConsoleLoop& loop, SkillBinding binding, std::function<void(const std::string&)> log)
    : loop_(loop), binding_(std::move(binding)), log_(std::move(log)) {
  // One worker unless the task file asks for more: the other core stays with the real-time threads.
  if (binding_.settings.threads == 0) binding_.settings.threads = 1;
  status_ = "skill " + binding_.task.name + ": press the skill pedal while operating";
  thread_ = std::thread([this] { serve(); });
}

SkillTrigger::~SkillTrigger() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

std::string SkillTrigger::status() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

std::shared_ptr<const skill::SkillResult> SkillTrigger::result() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return result_;
}

void SkillTrigger::setStatus(const std::string& s) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    status_ = s;
  }
  if (log_) log_(s);
}

// The instantiation runs at nice 10 on this thread and the pool it creates (made here, so that its workers
// inherit the priority): where the robot threads cannot have SCHED_FIFO (no privilege), the skill's computation
// must not starve their UDP links.
void SkillTrigger::serve() {
  if (!lowerThisThread(kSkillNice) && log_) log_("skill: could not lower the instantiation's priority");
  instantiator_ = std::make_unique<skill::Instantiator>(binding_.task, binding_.settings, binding_.vobs);
  while (!stop_.load(std::memory_order_acquire)) {
    const ConsoleSnapshot snap = loop_.snapshot();
    const teleop::SkillStatus& st = snap.out.skill;
    if (st.state == teleop::SkillState::Requested && st.request != answered_) answer(st.request, snap.out);
    observe(st);
    std::this_thread::sleep_for(kSkillPoll);
  }
}

// Instantiates at the held tips and answers the request.
void SkillTrigger::answer(std::uint32_t request, const teleop::TeleopOutput& out) {
  answered_ = request;
  setStatus("skill " + binding_.task.name + ": instantiating at the instruments' poses ...");
  auto result = std::make_shared<skill::SkillResult>();
  try {
    *result = instantiator_->apply(binding_.knowledge, sceneAt(binding_, out));
    instantiations_.fetch_add(1, std::memory_order_acq_rel);
  } catch (const std::exception& e) {
    result->ok = false;
    result->reason = e.what();
  }
  std::shared_ptr<const teleop::SkillPlan> plan;
  if (result->ok) {
    try {
      plan = std::make_shared<const teleop::SkillPlan>(skillPlan(*result, binding_.task, binding_.settings));
    } catch (const std::exception& e) {
      result->ok = false;
      result->reason = e.what();
    }
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    result_ = result;
    plan_ = plan;
  }
  generation_.fetch_add(1, std::memory_order_acq_rel);
  if (!plan) {
    loop_.refuseSkill(request);
    setStatus("skill " + binding_.task.name + " refused: " + result->reason);
    return;
  }
  loop_.offerSkill(request, plan);
  std::ostringstream s;
  s.precision(3);
  s << "skill " << binding_.task.name << ": preview (" << plan->duration()
    << " s); press the skill pedal to run it, the clutch to cancel";
  setStatus(s.str());
}

// The run's progress and how it ended, for status().
void SkillTrigger::observe(const teleop::SkillStatus& st) {
  const teleop::SkillState was = seen_state_;
  seen_state_ = st.state;
  if (st.state == teleop::SkillState::Running && was != teleop::SkillState::Running)
    setStatus("skill " + binding_.task.name + ": running; manual input blocked");
  if (st.state != teleop::SkillState::None || was == teleop::SkillState::None) return;
  if (st.last_end == teleop::SkillEnd::Refused) return;  // said by answer()
  std::ostringstream s;
  s.precision(3);
  s << "skill " << binding_.task.name << " " << teleop::toString(st.last_end);
  if (st.end_track > 0) s << " (track " << st.end_track << ")";
  for (int i = 0; i < st.release_count; ++i) {
    const teleop::ReleaseOutcome& r = st.releases[static_cast<std::size_t>(i)];
    if (!r.done) continue;
    s << "; track " << r.track << " opened at " << r.at_s << " s " << (r.by_force ? "on force " : "by the plan, force ")
      << r.force_n << " N";
  }
  s << "; the masters align in snap mode";
  setStatus(s.str());
}

}  // namespace aramis::control
