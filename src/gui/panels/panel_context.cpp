#include "panels/panel_context.hpp"

namespace aramis::gui {

kinematics::Pose PanelContext::tipOf(int track) const {
  if (current_tip) {
    if (const std::optional<kinematics::Pose> p = current_tip(track)) return *p;
  }
  const Track& t = setup.track(track);
  return kinematics::Pose::fromTransform(t.kinematics().tipPose(kinematics::ArmJoints{t.home, {}}));
}

SetUp PanelContext::setupWithSceneObjects() const {
  const collision::SceneObjects* objects = sceneObjects();
  return objects == nullptr ? setup : collision::withSceneObjects(setup, objects->objects());
}

}  // namespace aramis::gui
