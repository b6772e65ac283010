#include "robot_execution_bar.hpp"

#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>

#include <algorithm>

#include "aramis/control/control_unit.hpp"
#include "aramis/control/trajectory_player.hpp"
#include "aramis/trajectory/plan_checker.hpp"
#include "aramis/trajectory/planning_config.hpp"
#include "setup_model.hpp"

namespace aramis::gui {

namespace {

constexpr int kPollMs = 50;
constexpr double kApproachMmPerS = 20.0;
constexpr double kApproachRadPerS = kinematics::deg2rad(30.0);
constexpr double kApproachMinS = 1.0;

QString text(const std::string& s) { return QString::fromStdString(s); }

}  // namespace

RobotExecutionBar::RobotExecutionBar(const PanelContext& context, Source source, QWidget* parent)
    : QWidget(parent), context_(context), source_(std::move(source)) {
  confirm_ = [this](const QString& q) { return QMessageBox::question(this, tr("ARAMIS"), q) == QMessageBox::Yes; };
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(0, 0, 0, 0);
  start_ = new QPushButton(tr("Move to start"), this);
  start_->setObjectName("robots-move-to-start");
  run_ = new QPushButton(tr("Run on robots..."), this);
  run_->setObjectName("robots-run");
  stop_ = new QPushButton(tr("Stop"), this);
  stop_->setObjectName("robots-stop");
  stop_->setEnabled(false);
  bar_ = new QProgressBar(this);
  bar_->setObjectName("robots-progress");
  bar_->setRange(0, 1000);
  message_ = new QLabel(this);
  message_->setObjectName("robots-message");
  message_->setWordWrap(true);
  for (QWidget* w : {static_cast<QWidget*>(start_), static_cast<QWidget*>(run_), static_cast<QWidget*>(stop_),
                     static_cast<QWidget*>(bar_)})
    row->addWidget(w);
  row->addWidget(message_, 1);
  connect(start_, &QPushButton::clicked, this, [this] { moveToStart(); });
  connect(run_, &QPushButton::clicked, this, [this] { run(); });
  connect(stop_, &QPushButton::clicked, this, [this] { stop(); });
  connect(&timer_, &QTimer::timeout, this, [this] { poll(); });
}

RobotExecutionBar::~RobotExecutionBar() { stop(); }

QString RobotExecutionBar::message() const { return message_->text(); }
double RobotExecutionBar::progress() const { return player_ ? player_->progress() : bar_->value() / 1000.0; }

void RobotExecutionBar::say(const QString& t) {
  message_->setText(t);
  context_.say(t.toStdString());
}

// A linear key-frame plan per driven track from its measured tip to the plan's first pose, slow enough for both
// the tip speed and the turn, through the same checks as any plan.
std::optional<trajectory::PlanCheck> RobotExecutionBar::approach(const trajectory::PlanCheck& plan,
                                                                 std::string& why) const {
  trajectory::KeyFrameProgram program;
  for (const trajectory::TrackSamples& s : plan.tracks) {
    if (!s.planned || s.poses.empty()) continue;
    const model::Track& t = context_.setup.track(s.track);
    const kinematics::Transform now =
        t.kinematics().tipPose(kinematics::ArmJoints{context_.robots->track(t.id).measured, {}});
    const kinematics::Pose from = kinematics::Pose::fromTransform(now);
    const kinematics::Pose to{s.poses.front().position_mm, s.poses.front().orientation};
    const double duration = std::max({kApproachMinS, (to.position_mm - from.position_mm).norm() / kApproachMmPerS,
                                      from.orientation.angularDistance(to.orientation) / kApproachRadPerS});
    trajectory::KeyFramePlan p;
    p.track = t.id;
    p.interpolation = trajectory::Interpolation::Linear;
    p.mode = trajectory::Mode::Stop;
    p.keyframes = {{0.0, from, s.poses.front().grip, {}}, {duration, to, s.poses.front().grip, {}}};
    program.plans.push_back(p);
  }
  if (program.plans.empty()) {
    why = "the plan drives no robot";
    return std::nullopt;
  }
  trajectory::PlanChecker checker(context_.setup, trajectory::PlanningConfig::loadNamed("default"), rules_);
  trajectory::PlanCheck check = checker.check(program);
  if (!check.ok()) {
    why = "the way to the start: " + check.problems().front();
    return std::nullopt;
  }
  return check;
}

bool RobotExecutionBar::moveToStart() {
  std::string why;
  const std::optional<trajectory::PlanCheck> plan = source_ ? source_(why) : std::nullopt;
  if (!plan) {
    say(text(why));
    return false;
  }
  if (!context_.robots || !context_.robots->controlUnit()) {
    say(tr("no running robots: switch the servos on in the devices view"));
    return false;
  }
  const std::optional<trajectory::PlanCheck> way = approach(*plan, why);
  if (!way) {
    say(text(why));
    return false;
  }
  return play(*way, tr("moving to the start"));
}

bool RobotExecutionBar::run() {
  std::string why;
  const std::optional<trajectory::PlanCheck> plan = source_ ? source_(why) : std::nullopt;
  if (!plan) {
    say(text(why));
    return false;
  }
  if (!context_.robots || !context_.robots->controlUnit() || !context_.robots->servosOn()) {
    say(tr("no running robots: switch the servos on in the devices view"));
    return false;
  }
  if (!confirm_(tr("Run the plan (%1 s) on the robots? The e-stop stays at hand.").arg(plan->duration(), 0, 'f', 1)))
    return false;
  return play(*plan, tr("running on the robots"));
}

bool RobotExecutionBar::play(const trajectory::PlanCheck& check, const QString& what) {
  if (player_) return false;
  context_.robots->setCollisionRules(rules_);  // the gate allows what the checks allowed
  if (!context_.robots->controlUnit()) {
    say(text(context_.robots->status()));
    return false;
  }
  try {
    auto player = std::make_unique<control::TrajectoryPlayer>(
        *context_.robots->controlUnit(), std::make_shared<const trajectory::JointTrajectory>(check));
    player->start();
    player_ = std::move(player);
  } catch (const std::exception& e) {
    say(text(e.what()));
    return false;
  }
  what_ = what;
  start_->setEnabled(false);
  run_->setEnabled(false);
  stop_->setEnabled(true);
  bar_->setValue(0);
  say(what_);
  timer_.start(kPollMs);
  return true;
}

void RobotExecutionBar::stop() {
  if (player_) player_->cancel();
}

void RobotExecutionBar::poll() {
  if (!player_) return;
  bar_->setValue(static_cast<int>(std::lround(player_->progress() * 1000.0)));
  context_.showRunState(what_.toStdString() + " " + std::to_string(std::lround(player_->progress() * 100.0)) + " %");
  if (!player_->finished()) return;
  timer_.stop();
  const control::PlaybackResult r = player_->wait();
  player_.reset();
  context_.robots->setCollisionRules({});  // back to the full gate
  double worst = 0.0;
  for (const control::TrackPlaybackError& e : r.final_error) worst = std::max(worst, e.error_deg);
  if (!r.stop_reason.empty()) {
    say(tr("stopped: %1").arg(text(r.stop_reason)));
  } else if (r.cancelled) {
    say(tr("stopped by the user; the arms hold where they are"));
  } else {
    say(tr("%1: done, %2 controller cycles, within %3 deg of the last set-points")
            .arg(what_)
            .arg(r.cycles)
            .arg(worst, 0, 'f', 3));
  }
  context_.showRunState(message_->text().toStdString());
  start_->setEnabled(true);
  run_->setEnabled(true);
  stop_->setEnabled(false);
}

}  // namespace aramis::gui
