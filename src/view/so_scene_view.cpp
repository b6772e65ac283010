#include "aramis/view/so_scene_view.hpp"

#include <Inventor/nodes/SoMaterial.h>
#include <Inventor/nodes/SoSeparator.h>

#include "aramis/view/coin_conversions.hpp"
#include "aramis/view/so_primitives.hpp"

namespace aramis::view {

SoSceneView::SoSceneView(const model::SetUp& setup, const SceneViewStyle& style) : root_(new SoSeparator) {
  root_->ref();
  root_->setName(SbName("scene"));
  if (style.draw_floor) {
    // The floor of the operating room: the basis frame lies at the foot of the table.
    const double half = static_cast<double>(style.floor_half_extent_mm);
    root_->addChild(makeMaterial(SbColor(0.50f, 0.56f, 0.54f), 0.1f));
    root_->addChild(
        makeBox(kinematics::translation(kinematics::Vector3(0.0, -5.0, 0.0)), kinematics::Vector3(half, 5.0, half)));
  }
  for (const model::SceneBox& box : setup.scene) {
    auto* group = new SoSeparator;
    group->setName(SbName(("box_" + box.name).c_str()));  // SbName turns '-' into '_'
    group->addChild(makeMaterial(parseColor(box.color), 0.2f));
    group->addChild(makeBox(box.basis_T_box, box.half_extent_mm));
    root_->addChild(group);
  }
  auto* ports = new SoSeparator;
  ports->setName(SbName("ports"));
  ports->addChild(makeMaterial(SbColor(0.20f, 0.85f, 0.30f), 0.5f));
  for (const model::Track& track : setup.tracks)
    ports->addChild(makeSphere(toSbVec3f(track.port_mm), style.port_radius_mm));
  root_->addChild(ports);
}

SoSceneView::~SoSceneView() { root_->unref(); }

}  // namespace aramis::view
