#pragma once
// The pose editor of the scene browser (docs/gui.md "Scene browser"): position x, y, z (mm) and rotation
// as roll, pitch, yaw (deg; R = Rz(yaw) Ry(pitch) Rx(roll), turns about the fixed basis axes x, then y, then z)
// of one SoTransform, the object's own. The SoTransform is the one truth: every change of a field writes it,
// and a node sensor brings its changes from elsewhere (a loaded scene, a script) back into the fields. Its
// scale and scale orientation are left as they are.
#include <array>
#include <functional>

#include <QWidget>

#include "aramis/kinematics/frame.hpp"

class QDoubleSpinBox;
class SoNodeSensor;
class SoSensor;
class SoTransform;

namespace aramis::gui {

class TransformEditor : public QWidget {
 public:
  enum Field { X, Y, Z, Roll, Pitch, Yaw };
  static constexpr double kRangeMm = 5000.0;

  explicit TransformEditor(QWidget* parent = nullptr);
  ~TransformEditor() override;
  TransformEditor(const TransformEditor&) = delete;
  TransformEditor& operator=(const TransformEditor&) = delete;

  // Makes the transform to edit on the first write (the object had none).
  using Creator = std::function<SoTransform*()>;
  // The transform edited (ref'd meanwhile). nullptr with a creator: the fields show the identity and the first
  // edit creates the transform; nullptr without one: nothing to edit, the fields are disabled.
  void setTarget(SoTransform* transform, Creator create = {});
  SoTransform* target() const { return target_; }
  // What typing into the fields does: sets them (rotation in deg) and writes the target.
  void setPose(const kinematics::Vector3& position_mm, const kinematics::Vector3& roll_pitch_yaw_deg);
  QDoubleSpinBox* field(Field f) const { return fields_[static_cast<std::size_t>(f)]; }

  // R = Rz(yaw) Ry(pitch) Rx(roll) and back (pitch in [-90, 90] deg; at +-90 the roll takes all of the turn).
  static kinematics::Matrix3 rotationOf(const kinematics::Vector3& roll_pitch_yaw_deg);
  static kinematics::Vector3 rollPitchYawOf(const kinematics::Matrix3& rotation);

 private:
  void attach(SoTransform* transform);
  void readTarget();   // the fields from the transform
  void writeTarget();  // the transform from the fields
  static void changedCB(void* self, SoSensor* sensor);

  SoTransform* target_ = nullptr;
  Creator create_;
  SoNodeSensor* sensor_;
  std::array<QDoubleSpinBox*, 6> fields_{};
  bool updating_ = false;
};

}  // namespace aramis::gui
