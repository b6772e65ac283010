#include "panels/overlay.hpp"

#include <Inventor/nodes/SoCoordinate3.h>
#include <Inventor/nodes/SoDrawStyle.h>
#include <Inventor/nodes/SoLineSet.h>
#include <Inventor/nodes/SoMaterial.h>
#include <Inventor/nodes/SoSeparator.h>

#include "aramis/view/so_primitives.hpp"
#include "panels/plot_widget.hpp"

namespace aramis::gui {

SbColor toSbColor(int track) {
  const QColor c = trackColor(track);
  return {static_cast<float>(c.redF()), static_cast<float>(c.greenF()), static_cast<float>(c.blueF())};
}

OverlayLayer::OverlayLayer(SoSeparator* overlay, const std::string& name) : overlay_(overlay) {
  if (!overlay_) return;
  layer_ = new SoSeparator;
  layer_->ref();
  layer_->setName(name.c_str());
  overlay_->addChild(layer_);
}

OverlayLayer::~OverlayLayer() {
  if (!layer_) return;
  if (overlay_->findChild(layer_) >= 0) overlay_->removeChild(layer_);
  layer_->unref();
}

void OverlayLayer::clear() {
  vertices_ = markers_ = 0;
  lines_.clear();
  if (layer_) layer_->removeAllChildren();
}

void OverlayLayer::show(const std::vector<OverlayLine>& lines, const std::vector<OverlayMarker>& markers) {
  clear();
  for (const OverlayLine& l : lines) vertices_ += l.points.size();
  markers_ = markers.size();
  lines_ = lines;
  if (!layer_) return;
  auto* style = new SoDrawStyle;
  style->lineWidth = 2.0f;
  layer_->addChild(style);
  for (const OverlayLine& l : lines) {
    if (l.points.size() < 2) continue;
    auto* sep = new SoSeparator;
    sep->addChild(view::makeMaterial(l.color));
    auto* coords = new SoCoordinate3;
    coords->point.setNum(static_cast<int>(l.points.size()));
    SbVec3f* v = coords->point.startEditing();
    for (std::size_t i = 0; i < l.points.size(); ++i)
      v[i].setValue(static_cast<float>(l.points[i].x()), static_cast<float>(l.points[i].y()),
                    static_cast<float>(l.points[i].z()));
    coords->point.finishEditing();
    sep->addChild(coords);
    auto* line = new SoLineSet;
    line->numVertices.setValue(static_cast<int>(l.points.size()));
    sep->addChild(line);
    layer_->addChild(sep);
  }
  for (const OverlayMarker& m : markers) {
    auto* sep = new SoSeparator;
    sep->addChild(view::makeMaterial(m.color));
    sep->addChild(view::makeSphere(SbVec3f(static_cast<float>(m.position.x()), static_cast<float>(m.position.y()),
                                           static_cast<float>(m.position.z())),
                                   m.radius_mm));
    layer_->addChild(sep);
  }
}

}  // namespace aramis::gui
