#pragma once
// Running a plan on the robots from a panel (docs/gui-panels.md "Running on the robots"): the key-frame editor's
// checked plan, the learning panel's Teach-In replay of a recording and an applied skill go through the same bar.
//   - "Move to start": a slow approach (a linear key-frame plan from each arm's measured tip to the plan's first
//     pose, at most 20 mm/s and 30 deg/s, through the same checks), played first when the arms stand elsewhere;
//   - "Run on robots...": asks for confirmation, then plays the checked plan through the main window's running
//     ControlUnit with set-points on the controller's clock (control::TrajectoryPlayer, docs/control.md); the
//     player refuses a start away from the measured posture (nothing jumps);
//   - a progress bar, "Stop" (the arms hold where they are) and the result line; the e-stop of the devices view
//     and the main window stays at hand throughout.
// The plan comes from the panel (a source function) when the user presses a button, so it is always the current
// one; a panel without running robots (offline, servos off) gets the reason instead.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <QString>
#include <QTimer>
#include <QWidget>

#include "aramis/collision/collision_model.hpp"
#include "aramis/trajectory/plan_check.hpp"
#include "panel_context.hpp"

class QLabel;
class QProgressBar;
class QPushButton;

namespace aramis::control {
class TrajectoryPlayer;
}

namespace aramis::gui {

class RobotExecutionBar : public QWidget {
 public:
  // The checked plan to run, or empty with `why` set.
  using Source = std::function<std::optional<trajectory::PlanCheck>(std::string& why)>;
  using Confirm = std::function<bool(const QString& question)>;

  RobotExecutionBar(const PanelContext& context, Source source, QWidget* parent = nullptr);
  ~RobotExecutionBar() override;
  RobotExecutionBar(const RobotExecutionBar&) = delete;
  RobotExecutionBar& operator=(const RobotExecutionBar&) = delete;

  void setConfirm(Confirm confirm) { confirm_ = std::move(confirm); }
  // The collision rules of the checks and of the approach (a skill's allowed contacts).
  void setRules(collision::CollisionRules rules) { rules_ = std::move(rules); }

  bool moveToStart();  // false: message() says why
  bool run();          // false: refused or not confirmed (message() says why)
  void stop();
  bool running() const { return player_ != nullptr; }
  double progress() const;
  QString message() const;
  QPushButton* runButton() const { return run_; }

 private:
  bool play(const trajectory::PlanCheck& check, const QString& what);
  void poll();
  std::optional<trajectory::PlanCheck> approach(const trajectory::PlanCheck& plan, std::string& why) const;
  void say(const QString& text);

  PanelContext context_;
  Source source_;
  Confirm confirm_;
  collision::CollisionRules rules_;
  QPushButton *start_ = nullptr, *run_ = nullptr, *stop_ = nullptr;
  QProgressBar* bar_ = nullptr;
  QLabel* message_ = nullptr;
  QTimer timer_;
  std::unique_ptr<control::TrajectoryPlayer> player_;
  QString what_;
};

}  // namespace aramis::gui
