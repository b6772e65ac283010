#pragma once
// Coin3D view of the fixed scene of a set-up: the floor of the operating room,
// the scene boxes (table, patient, gantry) in their colours, and the ports as
// small spheres at the trocar points. Static: built once from the set-up.
#include <vector>

#include "aramis/model/setup.hpp"

class SoSeparator;

namespace aramis::view {

struct SceneViewStyle {
  float port_radius_mm = 9.0f;
  bool draw_floor = true;
  float floor_half_extent_mm = 3000.0f;
};

class SoSceneView {
 public:
  explicit SoSceneView(const model::SetUp& setup, const SceneViewStyle& style = {});
  ~SoSceneView();
  SoSceneView(const SoSceneView&) = delete;
  SoSceneView& operator=(const SoSceneView&) = delete;

  SoSeparator* root() const { return root_; }

 private:
  SoSeparator* root_;
};

}  // namespace aramis::view
