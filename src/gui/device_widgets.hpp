#pragma once
// Context widgets of the devices other than the robots (thesis 3.5), bound to the SetUpModel interface:
//  * QInstrumentWidget: the instrument's servo joints (wrist, the two fingers, shaft rotation) as sliders in
//    degrees within the ranges of the instrument description; each change is commanded at once (the
//    instrument's servos are rate limited), refresh() shows where the joints are.
//  * QPhantomWidget: a PHANToM's stylus pose (position in mm, orientation as roll-pitch-yaw in deg), its
//    button and inkwell state, and the force it displays; a force can be set for a test of the device.
#include <array>

#include <QWidget>

#include "setup_model.hpp"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QSlider;

namespace aramis::gui {

class QInstrumentWidget : public QWidget {
 public:
  static constexpr double kStepsPerDeg = 10.0;
  enum Joint { kWrist = 0, kFinger1, kFinger2, kShaftRoll, kJoints };

  QInstrumentWidget(SetUpModel& model, int track_id, QWidget* parent = nullptr);
  void refresh();
  QSlider* slider(int joint) const { return sliders_.at(static_cast<std::size_t>(joint)); }
  hal::InstrumentServos sliderJoints() const;

 private:
  SetUpModel& model_;
  int track_id_;
  std::array<QSlider*, kJoints> sliders_{};
  std::array<QLabel*, kJoints> values_{};
};

class QPhantomWidget : public QWidget {
 public:
  QPhantomWidget(SetUpModel& model, std::size_t index, QWidget* parent = nullptr);
  void refresh();
  QString poseText() const;

 private:
  SetUpModel& model_;
  std::size_t index_;
  QLabel* pose_ = nullptr;
  QLabel* buttons_ = nullptr;
  QLabel* force_ = nullptr;
  std::array<QDoubleSpinBox*, 3> force_in_{};
};

}  // namespace aramis::gui
