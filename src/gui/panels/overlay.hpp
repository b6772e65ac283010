#pragma once
// The previews a panel puts into the 3D view's overlay group (fig. 3.26): one named child separator per panel
// and purpose ("keyframes.path"), replaced whole on every update, so that panels never touch each other's
// nodes. Lines are polylines of points in the basis frame (mm); markers are small spheres.
#include <Inventor/SbColor.h>

#include <string>
#include <vector>

#include "aramis/kinematics/frame.hpp"

class SoSeparator;

namespace aramis::gui {

struct OverlayLine {
  std::vector<kinematics::Vector3> points;
  SbColor color{1.0f, 1.0f, 0.0f};
};

struct OverlayMarker {
  kinematics::Vector3 position = kinematics::Vector3::Zero();
  SbColor color{1.0f, 0.0f, 1.0f};
  float radius_mm = 2.0f;
};

class OverlayLayer {
 public:
  // `overlay` may be null: then every call is a no-op.
  OverlayLayer(SoSeparator* overlay, const std::string& name);
  ~OverlayLayer();
  OverlayLayer(const OverlayLayer&) = delete;
  OverlayLayer& operator=(const OverlayLayer&) = delete;

  void show(const std::vector<OverlayLine>& lines, const std::vector<OverlayMarker>& markers = {});
  void clear();
  // What is shown now (for tests): the number of line vertices and of markers.
  std::size_t vertexCount() const { return vertices_; }
  std::size_t markerCount() const { return markers_; }
  const std::vector<OverlayLine>& lines() const { return lines_; }

 private:
  SoSeparator* overlay_ = nullptr;
  SoSeparator* layer_ = nullptr;  // child of overlay_, referenced by us
  std::size_t vertices_ = 0, markers_ = 0;
  std::vector<OverlayLine> lines_;
};

SbColor toSbColor(int track);

}  // namespace aramis::gui
