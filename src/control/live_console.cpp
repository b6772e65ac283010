#include "aramis/control/live_console.hpp"

namespace aramis::control {

LiveConsole::LiveConsole(const model::SetUp& setup, const teleop::Program& program, ControlUnit& unit,
                         const LiveConsoleOptions& options)
    : setup_(setup) {
  const double rate_hz = 1e9 / static_cast<double>(options.loop.period.count());
  session_ = std::make_unique<teleop::TeleopSession>(setup_, program, rate_hz);
  session_->setContactObjects(options.contact_boxes);
  link_ = std::make_unique<TeleopLink>(unit, options.robots);
  loop_ = std::make_unique<ConsoleLoop>(*session_, *link_, unit, options.pedals, options.loop);
  if (options.skill) trigger_ = std::make_unique<SkillTrigger>(*loop_, *options.skill, options.skill_log);
}

LiveConsole::~LiveConsole() {
  trigger_.reset();
  if (loop_) loop_->stop();
}

}  // namespace aramis::control
