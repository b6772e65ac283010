#include "device_widgets.hpp"

#include <cmath>

#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>

namespace aramis::gui {

namespace {

int instrumentSteps(double rad) {
  return static_cast<int>(std::lround(kinematics::rad2deg(rad) * QInstrumentWidget::kStepsPerDeg));
}
double instrumentRad(int steps) {
  return kinematics::deg2rad(static_cast<double>(steps) / QInstrumentWidget::kStepsPerDeg);
}

double jointOf(const hal::InstrumentServos& q, int joint) {
  switch (joint) {
    case QInstrumentWidget::kWrist: return q.wrist_rad;
    case QInstrumentWidget::kFinger1: return q.finger1_rad;
    case QInstrumentWidget::kFinger2: return q.finger2_rad;
    default: return q.shaft_roll_rad;
  }
}

}  // namespace

QInstrumentWidget::QInstrumentWidget(SetUpModel& model, int track_id, QWidget* parent)
    : QWidget(parent), model_(model), track_id_(track_id) {
  setObjectName(QString("instrument_widget_%1").arg(track_id));
  const model::InstrumentDescription& d = model_.setup().track(track_id_).instrument;
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(new QLabel(QString("Track %1: %2").arg(track_id_).arg(QString::fromStdString(d.name))));
  auto* box = new QGroupBox(tr("Servo joints (deg)"), this);
  auto* grid = new QGridLayout(box);
  const char* names[kJoints] = {"wrist", "finger1", "finger2", "shaft_roll"};
  const kinematics::JointLimits* limits[kJoints] = {&d.geometry.pitch, &d.geometry.yaw, &d.geometry.yaw,
                                                    &d.geometry.roll};
  const hal::InstrumentServos now = model_.track(track_id_).instrument;
  for (int j = 0; j < kJoints; ++j) {
    const auto i = static_cast<std::size_t>(j);
    auto* s = new QSlider(Qt::Horizontal, box);
    s->setObjectName(names[j]);
    const bool fixed = !d.has_wrist && j != kShaftRoll;  // an endoscope has only its shaft rotation
    s->setRange(fixed ? 0 : instrumentSteps(limits[j]->min_rad), fixed ? 0 : instrumentSteps(limits[j]->max_rad));
    s->setEnabled(!fixed);
    s->setValue(instrumentSteps(jointOf(now, j)));
    connect(s, &QSlider::valueChanged, this, [this] { model_.commandInstrument(track_id_, sliderJoints()); });
    sliders_[i] = s;
    values_[i] = new QLabel(box);
    values_[i]->setMinimumWidth(70);
    grid->addWidget(new QLabel(names[j]), j, 0);
    grid->addWidget(s, j, 1);
    grid->addWidget(values_[i], j, 2);
  }
  layout->addWidget(box);
  layout->addStretch(1);
  refresh();
}

hal::InstrumentServos QInstrumentWidget::sliderJoints() const {
  const auto v = [this](int j) { return instrumentRad(sliders_[static_cast<std::size_t>(j)]->value()); };
  return {v(kShaftRoll), v(kWrist), v(kFinger1), v(kFinger2)};
}

void QInstrumentWidget::refresh() {
  const hal::InstrumentServos now = model_.track(track_id_).instrument;
  for (int j = 0; j < kJoints; ++j)
    values_[static_cast<std::size_t>(j)]->setText(QString("%1").arg(kinematics::rad2deg(jointOf(now, j)), 6, 'f', 1));
}

QPhantomWidget::QPhantomWidget(SetUpModel& model, std::size_t index, QWidget* parent)
    : QWidget(parent), model_(model), index_(index) {
  setObjectName(QString("phantom_widget_%1").arg(index));
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(new QLabel(QString::fromStdString(model_.phantom(index_).name)));
  pose_ = new QLabel(this);
  pose_->setObjectName("pose");
  buttons_ = new QLabel(this);
  buttons_->setObjectName("buttons");
  force_ = new QLabel(this);
  force_->setObjectName("force");
  layout->addWidget(pose_);
  layout->addWidget(buttons_);
  layout->addWidget(force_);
  auto* box = new QGroupBox(tr("Test force (N, frame P)"), this);
  auto* row = new QHBoxLayout(box);
  const double peak = model_.phantom(index_).peak_force_n;
  for (std::size_t i = 0; i < 3; ++i) {
    auto* spin = new QDoubleSpinBox(box);
    spin->setObjectName(QString("f%1").arg(QChar("xyz"[i])));
    spin->setRange(-peak, peak);
    spin->setDecimals(2);
    force_in_[i] = spin;
    row->addWidget(spin);
  }
  auto* apply = new QPushButton(tr("Apply"), box);
  apply->setObjectName("apply_force");
  connect(apply, &QPushButton::clicked, this, [this] {
    model_.setPhantomForce(index_,
                           kinematics::Vector3(force_in_[0]->value(), force_in_[1]->value(), force_in_[2]->value()));
    refresh();
  });
  auto* zero = new QPushButton(tr("Zero"), box);
  connect(zero, &QPushButton::clicked, this, [this] {
    for (QDoubleSpinBox* s : force_in_) s->setValue(0.0);
    model_.setPhantomForce(index_, kinematics::Vector3::Zero());
    refresh();
  });
  row->addWidget(apply);
  row->addWidget(zero);
  layout->addWidget(box);
  layout->addStretch(1);
  refresh();
}

QString QPhantomWidget::poseText() const { return pose_->text(); }

void QPhantomWidget::refresh() {
  const PhantomState s = model_.phantom(index_);
  const kinematics::Vector3 p = s.stylus.pose.translation();
  const kinematics::Vector3 rpy = s.stylus.pose.linear().eulerAngles(2, 1, 0);  // z, y, x
  pose_->setText(QString("Stylus at (%1, %2, %3) mm, rpy (%4, %5, %6) deg")
                     .arg(p.x(), 0, 'f', 1)
                     .arg(p.y(), 0, 'f', 1)
                     .arg(p.z(), 0, 'f', 1)
                     .arg(kinematics::rad2deg(rpy[2]), 0, 'f', 1)
                     .arg(kinematics::rad2deg(rpy[1]), 0, 'f', 1)
                     .arg(kinematics::rad2deg(rpy[0]), 0, 'f', 1));
  buttons_->setText(QString("Button %1, %2")
                        .arg(s.stylus.button ? "pressed" : "released")
                        .arg(s.stylus.in_inkwell ? "in the inkwell" : "out of the inkwell"));
  force_->setText(QString("Force (%1, %2, %3) N")
                      .arg(s.force_N.x(), 0, 'f', 2)
                      .arg(s.force_N.y(), 0, 'f', 2)
                      .arg(s.force_N.z(), 0, 'f', 2));
}

}  // namespace aramis::gui
