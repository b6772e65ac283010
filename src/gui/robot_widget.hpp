#pragma once
// QRobotWidget (thesis 3.5): the context widget of one robot. Joint sliders in degrees within the joint
// limits of the robot description; Cartesian moves of the instrument tip in the basis frame or in the tool
// frame (tip frame V) through the arm's IK (trocar constraint included); servos on and off.
// Real-time slider motion is off by default: moving a slider then only sets a target, and "Move" sends it
// after a confirmation dialog (offline move). With "Real-time" on, every slider change is commanded at once.
// The widget talks to the robot through the SetUpModel interface only; refresh() pulls the model state.
#include <array>
#include <functional>

#include <QString>
#include <QWidget>

#include "aramis/kinematics/arm_kinematics.hpp"
#include "setup_model.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;

namespace aramis::gui {

class QRobotWidget : public QWidget {
 public:
  // Asked before an offline move; true to go on. The default shows a question dialog.
  using Confirm = std::function<bool(const QString& question)>;
  static constexpr double kSliderStepsPerDeg = 10.0;  // slider resolution: 0.1 deg

  QRobotWidget(SetUpModel& model, int track_id, QWidget* parent = nullptr);

  int trackId() const { return track_id_; }
  void setConfirm(Confirm confirm) { confirm_ = std::move(confirm); }
  void refresh();  // from the main window's update timer

  // The joint targets the sliders show (rad).
  kinematics::Joints sliderJoints() const;
  // Moves to the sliders' targets (asks first); false when refused or not confirmed.
  bool moveToSliders();
  // Moves the tip by `delta` (translation mm, rotation) in the basis frame or the tool frame; the new joints
  // go to the sliders and, after confirmation, to the robot. False (with a message) when the IK fails.
  bool moveTip(const kinematics::Transform& delta, bool tool_frame);
  QString lastMessage() const;

  QSlider* slider(int joint) const { return sliders_.at(static_cast<std::size_t>(joint)); }
  QCheckBox* realtimeBox() const { return realtime_; }
  QCheckBox* servosBox() const { return servos_; }

 private:
  void buildJoints();
  QWidget* buildCartesian();
  void onSliderMoved(int joint);
  void setSliders(const kinematics::Joints& q);
  bool confirmed(const QString& question);
  kinematics::ArmJoints currentArmJoints() const;

  SetUpModel& model_;
  int track_id_;
  kinematics::ArmKinematics arm_;
  Confirm confirm_;
  bool pending_ = false;  // sliders changed by hand and not yet sent
  bool updating_ = false;
  std::array<QSlider*, kinematics::kRobotDof> sliders_{};
  std::array<QLabel*, kinematics::kRobotDof> values_{};
  QCheckBox* realtime_ = nullptr;
  QCheckBox* servos_ = nullptr;
  QPushButton* move_ = nullptr;
  std::array<QDoubleSpinBox*, 6> delta_{};  // dx, dy, dz (mm), rx, ry, rz (deg)
  QComboBox* frame_ = nullptr;
  QLabel* message_ = nullptr;
};

}  // namespace aramis::gui
