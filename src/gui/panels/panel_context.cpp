#include "panels/panel_context.hpp"

namespace aramis::gui {

kin::Pose PanelContext::tipOf(int track) const {
  if (current_tip) {
    if (const std::optional<kin::Pose> p = current_tip(track)) return *p;
  }
  const Track& t = setup.track(track);
  return kin::Pose::fromTransform(t.kinematics().tipPose(kin::ArmJoints{t.home, {}}));
}

SetUp PanelContext::setupWithSceneObjects() const {
  const collision::SceneObjects* objects = sceneObjects();
  return objects == nullptr ? setup : collision::withSceneObjects(setup, objects->objects());
}

}  // namespace aramis::gui
