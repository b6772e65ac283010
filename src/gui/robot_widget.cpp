#include "robot_widget.hpp"

#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>

namespace aramis::gui {

namespace {

int toSteps(double rad) {
  return static_cast<int>(std::lround(kinematics::rad2deg(rad) * QRobotWidget::kSliderStepsPerDeg));
}
double toRad(int steps) { return kinematics::deg2rad(static_cast<double>(steps) / QRobotWidget::kSliderStepsPerDeg); }

hal::InstrumentServos servoJoints(const kinematics::InstrumentJoints& j, const hal::InstrumentServos& current) {
  const double half_opening = 0.5 * (current.finger1_rad - current.finger2_rad);
  return {j.roll_rad, j.pitch_rad, j.yaw_rad + half_opening, j.yaw_rad - half_opening};
}

}  // namespace

QRobotWidget::QRobotWidget(SetUpModel& model, int track_id, QWidget* parent)
    : QWidget(parent), model_(model), track_id_(track_id), arm_(model.setup().track(track_id).kinematics()) {
  setObjectName(QString("robot_widget_%1").arg(track_id));
  confirm_ = [this](const QString& question) {
    return QMessageBox::question(this, tr("Move the robot"), question) == QMessageBox::Yes;
  };
  auto* layout = new QVBoxLayout(this);
  const model::Track& t = model_.setup().track(track_id_);
  layout->addWidget(new QLabel(QString("Track %1 (%2): %3 with %4")
                                   .arg(t.id)
                                   .arg(QString::fromStdString(t.name), QString::fromStdString(t.robot.model),
                                        QString::fromStdString(t.instrument.name))));
  buildJoints();
  layout->addWidget(buildCartesian());
  message_ = new QLabel(this);
  message_->setWordWrap(true);
  layout->addWidget(message_);
  layout->addStretch(1);
  setSliders(model_.track(track_id_).measured);
  refresh();
}

void QRobotWidget::buildJoints() {
  auto* box = new QGroupBox(tr("Joints (deg)"), this);
  auto* grid = new QGridLayout(box);
  const model::Track& t = model_.setup().track(track_id_);
  for (int j = 0; j < kinematics::kRobotDof; ++j) {
    const kinematics::JointLimits& l = t.robot.chain.limits(j);
    const std::string& name = t.robot.joint_names[j];
    grid->addWidget(new QLabel(name.empty() ? QString("J%1").arg(j + 1) : QString::fromStdString(name)), j, 0);
    auto* s = new QSlider(Qt::Horizontal, box);
    s->setObjectName(QString("joint%1").arg(j + 1));
    s->setRange(static_cast<int>(std::ceil(kinematics::rad2deg(l.min_rad) * kSliderStepsPerDeg)),
                static_cast<int>(std::floor(kinematics::rad2deg(l.max_rad) * kSliderStepsPerDeg)));
    s->setSingleStep(10);
    s->setPageStep(100);
    s->setToolTip(QString("%1 .. %2 deg")
                      .arg(kinematics::rad2deg(l.min_rad), 0, 'f', 1)
                      .arg(kinematics::rad2deg(l.max_rad), 0, 'f', 1));
    connect(s, &QSlider::valueChanged, this, [this, j] { onSliderMoved(j); });
    sliders_[static_cast<std::size_t>(j)] = s;
    grid->addWidget(s, j, 1);
    auto* value = new QLabel(box);
    value->setMinimumWidth(140);
    values_[static_cast<std::size_t>(j)] = value;
    grid->addWidget(value, j, 2);
  }
  auto* row = new QHBoxLayout;
  realtime_ = new QCheckBox(tr("Real-time"), box);
  realtime_->setObjectName("realtime");
  realtime_->setToolTip(tr("Send every slider change to the robot at once"));
  realtime_->setChecked(false);
  servos_ = new QCheckBox(tr("Servos on"), box);
  servos_->setObjectName("servos");
  servos_->setChecked(model_.servosOn());
  connect(servos_, &QCheckBox::toggled, this, [this](bool on) {
    if (updating_) return;
    model_.setServos(on);
  });
  move_ = new QPushButton(tr("Move"), box);
  move_->setObjectName("move");
  connect(move_, &QPushButton::clicked, this, [this] { moveToSliders(); });
  auto* reset = new QPushButton(tr("Reset"), box);
  reset->setToolTip(tr("Sliders back to the robot's joints"));
  connect(reset, &QPushButton::clicked, this, [this] {
    pending_ = false;
    setSliders(model_.track(track_id_).measured);
  });
  row->addWidget(realtime_);
  row->addWidget(servos_);
  row->addStretch(1);
  row->addWidget(reset);
  row->addWidget(move_);
  grid->addLayout(row, kinematics::kRobotDof, 0, 1, 3);
  layout()->addWidget(box);
}

QWidget* QRobotWidget::buildCartesian() {
  auto* box = new QGroupBox(tr("Cartesian move of the instrument tip"), this);
  auto* form = new QGridLayout(box);
  const char* names[6] = {"dx", "dy", "dz", "rx", "ry", "rz"};
  for (int i = 0; i < 6; ++i) {
    auto* spin = new QDoubleSpinBox(box);
    spin->setObjectName(names[i]);
    spin->setRange(i < 3 ? -200.0 : -90.0, i < 3 ? 200.0 : 90.0);
    spin->setSuffix(i < 3 ? " mm" : " deg");
    spin->setDecimals(1);
    delta_[static_cast<std::size_t>(i)] = spin;
    form->addWidget(new QLabel(names[i]), i / 3, 2 * (i % 3));
    form->addWidget(spin, i / 3, 2 * (i % 3) + 1);
  }
  frame_ = new QComboBox(box);
  frame_->setObjectName("frame");
  frame_->addItem(tr("Basis frame"));
  frame_->addItem(tr("Tool frame"));
  auto* go = new QPushButton(tr("Move tip"), box);
  go->setObjectName("cartesian_move");
  connect(go, &QPushButton::clicked, this, [this] {
    const auto v = [this](int i) { return delta_[static_cast<std::size_t>(i)]->value(); };
    const kinematics::Matrix3 r = kinematics::rotZ(kinematics::deg2rad(v(5))) *
                                  kinematics::rotY(kinematics::deg2rad(v(4))) *
                                  kinematics::rotX(kinematics::deg2rad(v(3)));
    moveTip(kinematics::makeTransform(r, kinematics::Vector3(v(0), v(1), v(2))), frame_->currentIndex() == 1);
  });
  form->addWidget(frame_, 2, 0, 1, 3);
  form->addWidget(go, 2, 3, 1, 3);
  return box;
}

void QRobotWidget::setSliders(const kinematics::Joints& q) {
  updating_ = true;
  for (int j = 0; j < kinematics::kRobotDof; ++j) sliders_[static_cast<std::size_t>(j)]->setValue(toSteps(q[j]));
  updating_ = false;
}

kinematics::Joints QRobotWidget::sliderJoints() const {
  kinematics::Joints q;
  for (int j = 0; j < kinematics::kRobotDof; ++j) q[j] = toRad(sliders_[static_cast<std::size_t>(j)]->value());
  return q;
}

void QRobotWidget::onSliderMoved(int /*joint*/) {
  if (updating_) return;
  if (realtime_->isChecked()) {
    model_.command(track_id_, sliderJoints());
    pending_ = false;
  } else {
    pending_ = true;
  }
  refresh();
}

bool QRobotWidget::confirmed(const QString& question) { return !confirm_ || confirm_(question); }

bool QRobotWidget::moveToSliders() {
  const kinematics::Joints target = sliderJoints();
  const kinematics::Joints from = model_.track(track_id_).measured;
  const double largest = kinematics::rad2deg((target - from).cwiseAbs().maxCoeff());
  if (!confirmed(QString("Move robot %1 to the slider posture (largest joint change %2 deg)?")
                     .arg(track_id_)
                     .arg(largest, 0, 'f', 1))) {
    message_->setText(tr("Move not confirmed."));
    return false;
  }
  model_.command(track_id_, target);
  pending_ = false;
  message_->setText(tr("Moving to the slider posture."));
  return true;
}

kinematics::ArmJoints QRobotWidget::currentArmJoints() const {
  const TrackState s = model_.track(track_id_);
  return {s.measured, armInstrumentJoints(s.instrument)};
}

bool QRobotWidget::moveTip(const kinematics::Transform& delta, bool tool_frame) {
  const kinematics::ArmJoints current = currentArmJoints();
  const kinematics::Transform tip = arm_.tipPose(current);
  // A basis-frame move turns about the tip (not the basis origin) and shifts along the basis axes.
  const kinematics::Transform target =
      tool_frame ? kinematics::Transform(tip * delta)
                 : kinematics::makeTransform(delta.linear() * tip.linear(), tip.translation() + delta.translation());
  const kinematics::ArmSolution s = arm_.solve(target, current);
  if (!s.ok) {
    message_->setText(QString("No solution: %1").arg(QString::fromStdString(s.message)));
    return false;
  }
  setSliders(s.joints.robot);
  pending_ = true;
  if (!confirmed(QString("Move the tip of robot %1 by (%2, %3, %4) mm in the %5?")
                     .arg(track_id_)
                     .arg(delta.translation().x(), 0, 'f', 1)
                     .arg(delta.translation().y(), 0, 'f', 1)
                     .arg(delta.translation().z(), 0, 'f', 1)
                     .arg(tool_frame ? "tool frame" : "basis frame"))) {
    message_->setText(tr("Move not confirmed."));
    return false;
  }
  model_.command(track_id_, s.joints.robot);
  model_.commandInstrument(track_id_, servoJoints(s.joints.instrument, model_.track(track_id_).instrument));
  pending_ = false;
  message_->setText(tr("Moving the tip."));
  return true;
}

QString QRobotWidget::lastMessage() const { return message_->text(); }

void QRobotWidget::refresh() {
  const TrackState s = model_.track(track_id_);
  if (!pending_ && !realtime_->isChecked() && !sliders_[0]->isSliderDown()) setSliders(s.measured);
  for (int j = 0; j < kinematics::kRobotDof; ++j) {
    const auto i = static_cast<std::size_t>(j);
    values_[i]->setText(QString("%1 (at %2)")
                            .arg(static_cast<double>(sliders_[i]->value()) / kSliderStepsPerDeg, 7, 'f', 1)
                            .arg(kinematics::rad2deg(s.measured[j]), 7, 'f', 1));
  }
  updating_ = true;
  servos_->setChecked(model_.servosOn());
  updating_ = false;
  move_->setEnabled(pending_ && model_.servosOn());
}

}  // namespace aramis::gui
