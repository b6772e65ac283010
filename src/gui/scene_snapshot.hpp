#pragma once
// Pictures of the GUI for --screenshot (docs/gui.md): the main window as Qt
// paints it, with the 3D view read back from the viewer's own GL widget. The
// scene is rendered once more into the widget's back buffer and read from there
// before any buffer swap, because what a front buffer holds after a swap is
// undefined (black under Xvfb). Works wherever the window itself renders, Xvfb
// with Mesa's software rasteriser included; no off-screen context is needed.
#include <QImage>

class QWidget;
class SoQtViewer;

namespace aramis::gui {

// The viewer's scene at the size of its GL widget; null when it has no GL widget.
QImage grabViewer(const SoQtViewer& viewer);
// `window` with the viewer's picture painted over its GL widget; null when the
// 3D view could not be read back.
QImage grabWindowWithScene(QWidget& window, const SoQtViewer& viewer);

}  // namespace aramis::gui
