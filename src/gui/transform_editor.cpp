#include "transform_editor.hpp"

#include <algorithm>
#include <cmath>

#include <Inventor/nodes/SoTransform.h>
#include <Inventor/sensors/SoNodeSensor.h>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QSignalBlocker>

#include "aramis/view/coin_conversions.hpp"

namespace aramis::gui {

namespace {

constexpr double kSameRotation = 1e-4;  // rotation matrices this close keep the fields' angles

kinematics::Matrix3 rotationOfSb(const SbRotation& r) {
  float x = 0, y = 0, z = 0, w = 1;
  r.getValue(x, y, z, w);
  const auto d = [](float v) { return static_cast<double>(v); };
  return kinematics::Quaternion(d(w), d(x), d(y), d(z)).normalized().toRotationMatrix();
}

}  // namespace

TransformEditor::TransformEditor(QWidget* parent)
    : QWidget(parent), sensor_(new SoNodeSensor(&TransformEditor::changedCB, this)) {
  setObjectName("transform_editor");
  auto* form = new QFormLayout(this);
  form->setContentsMargins(0, 0, 0, 0);
  const char* names[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  const QString labels[] = {tr("x (mm)"),     tr("y (mm)"),      tr("z (mm)"),
                            tr("roll (deg)"), tr("pitch (deg)"), tr("yaw (deg)")};
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    auto* box = new QDoubleSpinBox(this);
    box->setObjectName(QString("transform_%1").arg(names[i]));
    const bool angle = i >= static_cast<std::size_t>(Roll);
    box->setRange(angle ? -180.0 : -kRangeMm, angle ? 180.0 : kRangeMm);
    box->setDecimals(3);
    box->setSingleStep(angle ? 5.0 : 10.0);
    box->setWrapping(angle);
    box->setKeyboardTracking(false);
    connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] {
      if (!updating_) writeTarget();
    });
    form->addRow(labels[i], box);
    fields_[i] = box;
  }
  setTarget(nullptr);
}

TransformEditor::~TransformEditor() {
  setTarget(nullptr);
  delete sensor_;
}

void TransformEditor::setTarget(SoTransform* transform, Creator create) {
  create_ = transform == nullptr ? std::move(create) : Creator{};
  attach(transform);
  for (QDoubleSpinBox* box : fields_) box->setEnabled(target_ != nullptr || create_);
  if (target_ == nullptr && create_) {  // the identity until the first edit
    updating_ = true;
    for (QDoubleSpinBox* box : fields_) {
      const QSignalBlocker block(box);
      box->setValue(0.0);
    }
    updating_ = false;
  }
  readTarget();
}

void TransformEditor::attach(SoTransform* transform) {
  if (transform == target_) return;
  sensor_->detach();
  if (target_ != nullptr) target_->unref();
  target_ = transform;
  if (target_ != nullptr) {
    target_->ref();
    sensor_->attach(target_);
  }
}

void TransformEditor::setPose(const kinematics::Vector3& position_mm, const kinematics::Vector3& roll_pitch_yaw_deg) {
  updating_ = true;
  for (int i = 0; i < 3; ++i) {
    field(static_cast<Field>(X + i))->setValue(position_mm[i]);
    field(static_cast<Field>(Roll + i))->setValue(roll_pitch_yaw_deg[i]);
  }
  updating_ = false;
  writeTarget();
}

kinematics::Matrix3 TransformEditor::rotationOf(const kinematics::Vector3& rpy_deg) {
  const kinematics::Vector3 a = rpy_deg * kinematics::deg2rad(1.0);
  return (Eigen::AngleAxisd(a.z(), kinematics::Vector3::UnitZ()) *
          Eigen::AngleAxisd(a.y(), kinematics::Vector3::UnitY()) *
          Eigen::AngleAxisd(a.x(), kinematics::Vector3::UnitX()))
      .toRotationMatrix();
}

kinematics::Vector3 TransformEditor::rollPitchYawOf(const kinematics::Matrix3& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  double roll = 0.0, yaw = 0.0;
  if (std::abs(r(2, 0)) < 1.0 - 1e-12) {
    roll = std::atan2(r(2, 1), r(2, 2));
    yaw = std::atan2(r(1, 0), r(0, 0));
  } else {  // gimbal lock: yaw 0, the roll takes the turn about the common axis
    roll = std::atan2(-r(1, 2), r(1, 1));
  }
  return kinematics::Vector3(roll, pitch, yaw) * kinematics::rad2deg(1.0);
}

void TransformEditor::readTarget() {
  if (target_ == nullptr) return;
  const SbVec3f t = target_->translation.getValue();
  const kinematics::Matrix3 r = rotationOfSb(target_->rotation.getValue());
  const kinematics::Vector3 shown(field(Roll)->value(), field(Pitch)->value(), field(Yaw)->value());
  const bool same_rotation = (rotationOf(shown) - r).cwiseAbs().maxCoeff() < kSameRotation;
  const kinematics::Vector3 rpy = same_rotation ? shown : rollPitchYawOf(r);
  updating_ = true;
  for (int i = 0; i < 3; ++i) {
    QDoubleSpinBox* position = field(static_cast<Field>(X + i));
    QDoubleSpinBox* angle = field(static_cast<Field>(Roll + i));
    const QSignalBlocker block_position(position);
    const QSignalBlocker block_angle(angle);
    position->setValue(static_cast<double>(t[i]));
    angle->setValue(rpy[i]);
  }
  updating_ = false;
}

void TransformEditor::writeTarget() {
  if (target_ == nullptr && create_) {
    const Creator create = std::move(create_);
    create_ = {};
    attach(create());
  }
  if (target_ == nullptr) return;
  const kinematics::Vector3 p(field(X)->value(), field(Y)->value(), field(Z)->value());
  const kinematics::Vector3 rpy(field(Roll)->value(), field(Pitch)->value(), field(Yaw)->value());
  target_->translation = view::toSbVec3f(p);
  target_->rotation = view::toSbRotation(rotationOf(rpy));
}

void TransformEditor::changedCB(void* self, SoSensor* /*sensor*/) { static_cast<TransformEditor*>(self)->readTarget(); }

}  // namespace aramis::gui
