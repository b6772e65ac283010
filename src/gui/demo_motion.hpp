#pragma once
// A stand-in model for the robots until the simulated HAL drives the GUI: per
// track the instrument tip follows a slow Lissajous path in the situs with its
// axis on the port line, and the joints come from the real arm kinematics
// (trocar + robot IK, continuous from the previous cycle). It knows nothing of
// views: the GUI reads joints() on its timer.
#include <vector>

#include "aramis/kinematics/arm_kinematics.hpp"
#include "aramis/model/setup.hpp"

namespace aramis::gui {

class DemoMotion {
 public:
  explicit DemoMotion(const SetUp& setup);

  // Moves every track to its tip pose at time_s after the start. A pose the arm
  // cannot reach leaves that track where it was.
  void advanceTo(double time_s);
  double time() const { return time_s_; }

  // Throws std::out_of_range for an unknown track.
  const kin::Joints& joints(int track_id) const;
  const std::vector<int>& trackIds() const { return track_ids_; }
  // The tip pose a track is commanded to at the current time (basis frame).
  kin::Transform tipPose(int track_id) const;

 private:
  struct TrackMotion {
    kin::ArmKinematics arm;
    kin::Vector3 port;
    kin::Vector3 center;  // middle of the tip's path
    double phase_rad;
    kin::ArmJoints joints;
  };
  const TrackMotion& track(int track_id) const;
  kin::Transform tipAt(const TrackMotion& t, double time_s) const;

  std::vector<int> track_ids_;
  std::vector<TrackMotion> tracks_;
  double time_s_ = 0.0;
};

}  // namespace aramis::gui
