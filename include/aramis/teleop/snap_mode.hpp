#pragma once
// Snap mode (thesis 3.4.2): two masters, up to four manipulators. Per master:
//   Engaged --clutch--> Declutched (the instrument holds its pose)
//   Declutched --clutch--> Returning: the next manipulator of the master's list is
//       selected and returns to its initial posture (one the stylus can easily
//       resemble)
//   Engaged or Declutched --snap pedal--> Returning with the next manipulator at once
//   Returning --manipulator at its initial posture--> Aligning: the equivalent angle-axis
//       difference between stylus and instrument is shown; the instrument's wrist turns
//       towards the stylus at align_speed (0: the operator alone aligns, as in the thesis)
//   Aligning --difference below the threshold--> Engaged (clutched in automatically)
// The pedals are edge-triggered (a press, not the held state, switches). The class
// is a pure state machine; the caller moves the manipulators and reports back.
#include <string>
#include <vector>

#include "aramis/kinematics/frame.hpp"

namespace aramis::teleop {

enum class SnapState { Disconnected, Engaged, Declutched, Returning, Aligning };
const char* toString(SnapState s);

struct SnapParams {
  double align_threshold_rad = kinematics::deg2rad(10.0);
  // How fast the selected instrument turns towards the stylus while aligning (rad/s); 0: it holds still and the
  // operator aligns the stylus (thesis 3.4.2), which never completes with a stylus the operator does not move.
  double align_speed_rad_s = kinematics::deg2rad(90.0);
};

// The pedal levels of one cycle for snap mode.
struct SnapPedals {
  bool clutch = false;
  bool snap = false;  // go to the next manipulator at once
};

class SnapMode {
 public:
  // `tracks`: the manipulators this master may drive, in switching order; `first` among them.
  SnapMode(std::vector<int> tracks, int first, const SnapParams& params = {});

  // startstop: connect (the PHANToM is reset onto the current track's instrument, thesis
  // 3.4.1 step 3, so the master is Engaged at once) or disconnect.
  void connect();
  void disconnect();
  // Hand back after an automatic motion (a skill run): connected again, the selected manipulator aligning with the
  // stylus before it drives (it stays where the motion left it).
  void align() { state_ = SnapState::Aligning; }

  // Per cycle: the pedal levels, whether the selected manipulator has reached its initial posture
  // (Returning), and the current stylus/instrument orientation difference.
  void update(const SnapPedals& pedals, bool at_initial_posture, double orientation_error_rad);
  void update(bool clutch_pressed, bool at_initial_posture, double orientation_error_rad) {
    update(SnapPedals{clutch_pressed, false}, at_initial_posture, orientation_error_rad);
  }

  SnapState state() const { return state_; }
  int track() const { return tracks_[index_]; }  // the selected (driven or to-be-driven) manipulator
  bool drives() const { return state_ == SnapState::Engaged; }
  bool justEngaged() const { return just_engaged_; }  // true in the cycle of the clutch-in
  double lastOrientationError() const { return last_error_; }

 private:
  std::vector<int> tracks_;
  std::size_t index_ = 0;
  SnapParams params_;
  SnapState state_ = SnapState::Disconnected;
  void selectNext();
  bool clutch_was_pressed_ = false, snap_was_pressed_ = false;
  bool just_engaged_ = false;
  double last_error_ = 0.0;
};

}  // namespace aramis::teleop
