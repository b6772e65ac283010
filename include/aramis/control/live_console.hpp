#pragma once
// LiveConsole (docs/teleop.md "The live console"): one live teleoperation session on a running ControlUnit -- the
// session, its binding to the unit's robots (TeleopLink) and the ConsoleLoop that runs it -- for the GUI's online
// panel and `aramis-cli teleop --live`. Constructed Idle; start() moves the instruments in and the loop runs until
// the object goes (or finish()); the masters connect on the startstop pedal.
#include <memory>
#include <optional>
#include <vector>

#include "aramis/collision/obb.hpp"
#include "aramis/control/console_loop.hpp"
#include "aramis/control/skill_trigger.hpp"
#include "aramis/control/teleop_link.hpp"

namespace aramis::control {

struct LiveConsoleOptions {
  bool robots = true;                          // stream to the robots (false: simulation only, the unit's masters)
  std::vector<const hal::FootPedals*> pedals;  // OR-ed pedal sources
  std::vector<collision::Obb> contact_boxes;   // the scene's obstacles for the virtual contacts
  ConsoleLoopOptions loop;
  // The program's skill on the skill pedal (its task, learned knowledge and scene); none: the pedal does nothing.
  std::optional<SkillBinding> skill;
  std::function<void(const std::string&)> skill_log;
};

class LiveConsole {
 public:
  // Throws std::invalid_argument (a program master the unit lacks, a set-up the program does not fit).
  LiveConsole(const model::SetUp& setup, const teleop::Program& program, ControlUnit& unit,
              const LiveConsoleOptions& options);
  ~LiveConsole();
  LiveConsole(const LiveConsole&) = delete;
  LiveConsole& operator=(const LiveConsole&) = delete;

  void start() { loop_->start(); }
  void finish() { loop_->stop(); }  // ends the loop thread (the unit and its robots stay)
  ConsoleLoop& loop() { return *loop_; }
  const ConsoleLoop& loop() const { return *loop_; }
  bool robots() const { return link_->robots(); }
  const teleop::Program& program() const { return session_->program(); }
  const SkillTrigger* skill() const { return trigger_.get(); }

 private:
  model::SetUp setup_;  // the session refers to it
  std::unique_ptr<teleop::TeleopSession> session_;
  std::unique_ptr<TeleopLink> link_;
  std::unique_ptr<ConsoleLoop> loop_;
  std::unique_ptr<SkillTrigger> trigger_;  // after loop_: it goes first
};

}  // namespace aramis::control
