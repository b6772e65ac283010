#pragma once
// Coin3D view of a whole set-up: the scene, and per track the robot with its
// instrument. It knows no model objects: whoever owns the joint state pushes it
// in with setJoints() (the GUI does so from a timer, thesis 3.5 updateGUI).
// The root holds the lights of the operating room but no camera, so viewers
// and off-screen renderers can put their own camera in front of it.
#include <memory>
#include <vector>

#include "aramis/model/setup.hpp"
#include "aramis/view/so_instrument_view.hpp"
#include "aramis/view/so_robot_view.hpp"
#include "aramis/view/so_scene_view.hpp"

class SoPerspectiveCamera;
class SoSeparator;

namespace aramis::view {

class SoSetupView {
 public:
  explicit SoSetupView(const model::SetUp& setup);
  ~SoSetupView();
  SoSetupView(const SoSetupView&) = delete;
  SoSetupView& operator=(const SoSetupView&) = delete;

  SoSeparator* root() const { return root_; }

  // Throws std::out_of_range for a track id the set-up does not have.
  void setJoints(int track_id, const kinematics::Joints& q);
  // The track's instrument joints and jaw opening (its instrument view).
  void setInstrumentJoints(int track_id, const kinematics::InstrumentJoints& joints, double opening_rad = 0.0);
  SoInstrumentView& instrument(int track_id);
  const SoInstrumentView& instrument(int track_id) const;
  SoRobotView& robot(int track_id);
  const SoRobotView& robot(int track_id) const;
  const std::vector<int>& trackIds() const { return track_ids_; }

 private:
  std::size_t index(int track_id) const;

  SoSeparator* root_;
  std::unique_ptr<SoSceneView> scene_;
  std::vector<int> track_ids_;
  std::vector<std::unique_ptr<SoRobotView>> robots_;
  std::vector<std::unique_ptr<SoInstrumentView>> instruments_;
};

// A camera in front of and above the operating table looking at the situs, with
// the whole set-up in view (aspect: width / height of the viewport). New node,
// reference count 0.
SoPerspectiveCamera* makeOverviewCamera(const model::SetUp& setup, float aspect);

}  // namespace aramis::view
