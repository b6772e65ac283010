#pragma once
// SkillTrigger (docs/teleop.md "The knot on a foot switch", thesis 5.7.6): the learned skill on the console's skill
// pedal. A worker thread (not real-time) watches the ConsoleLoop's snapshot; when the session asks for the skill it
// takes the instruments' tips as they hold, instantiates the program's task there (skill::Instantiator, the scene's
// obstacles and collision boxes included) and offers the plan to the session, which shows the preview and waits
// for the pedal to confirm; a refusal hands back to the masters with the instantiator's reason in status().
// The instantiation runs at nice 10 with one worker (unless the task's apply.threads asks for more), so that it
// never takes the cores of the robot, PHANToM and console threads where those cannot run SCHED_FIFO.
//
// skillPlan() turns an instantiated skill into the plan the session plays: the tracks' samples, and for every
// force tasklet that ends with the gripper opening, the pull's samples, where the plan itself opens and the
// learned force (the peak of the plan's expected force over the pull).
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "aramis/model/scene.hpp"
#include "aramis/skill/instantiation.hpp"
#include "aramis/skill/task.hpp"
#include "aramis/teleop/skill_execution.hpp"
#include "aramis/teleop/teleop_session.hpp"

namespace aramis::control {

class ConsoleLoop;

// What the skill pedal instantiates.
struct SkillBinding {
  skill::Task task;
  nlohmann::json knowledge;  // skill::KnowledgeBase::knowledge(task)
  skill::InstantiationSettings settings;
  skill::VobsBackend vobs;                      // empty: the CPU back end on settings.threads
  model::SetUp setup;                           // the set-up as the instantiation sees it (the scene's boxes included)
  std::vector<model::SceneObstacle> obstacles;  // no tip may enter them
};

// Throws std::invalid_argument when the result is not a skill (refused, or no samples).
teleop::SkillPlan skillPlan(const skill::SkillResult& result, const skill::Task& task,
                            const skill::InstantiationSettings& settings);
// The scene at the session's commands: every task track's tip now, the task's initial grips, the thread end where
// the last task track holds it, the binding's obstacles.
model::Scene sceneAt(const SkillBinding& binding, const teleop::TeleopOutput& out);

class SkillTrigger {
 public:
  // Starts the worker; `log` gets one line per request and outcome.
  SkillTrigger(ConsoleLoop& loop, SkillBinding binding, std::function<void(const std::string&)> log = {});
  ~SkillTrigger();
  SkillTrigger(const SkillTrigger&) = delete;
  SkillTrigger& operator=(const SkillTrigger&) = delete;

  // Any thread: a line for the surgeon ("instantiating knot-tying ...", "refused: ...", "preview: ...").
  std::string status() const;
  // Any thread: the last instantiation (for the preview), null before the first; generation() grows with each.
  std::shared_ptr<const skill::SkillResult> result() const;
  std::uint64_t generation() const { return generation_.load(std::memory_order_acquire); }
  std::uint64_t instantiations() const { return instantiations_.load(std::memory_order_acquire); }

 private:
  void serve();
  void answer(std::uint32_t request, const teleop::TeleopOutput& out);
  void observe(const teleop::SkillStatus& st);
  void setStatus(const std::string& s);

  ConsoleLoop& loop_;
  SkillBinding binding_;
  std::function<void(const std::string&)> log_;
  std::unique_ptr<skill::Instantiator> instantiator_;
  mutable std::mutex mutex_;
  std::string status_;
  std::shared_ptr<const skill::SkillResult> result_;
  std::shared_ptr<const teleop::SkillPlan> plan_;  // kept here: the loop thread never frees a plan
  std::atomic<std::uint64_t> generation_{0}, instantiations_{0};
  std::atomic<bool> stop_{false};
  std::uint32_t answered_ = 0;
  teleop::SkillState seen_state_ = teleop::SkillState::None;
  std::thread thread_;
};

}  // namespace aramis::control
