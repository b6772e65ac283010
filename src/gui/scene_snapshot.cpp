#include "scene_snapshot.hpp"

#include <Inventor/Qt/viewers/SoQtViewer.h>
#include <Inventor/SoSceneManager.h>
#include <QGLWidget>
#include <QPainter>
#include <QWidget>

namespace aramis::gui {

QImage grabViewer(const SoQtViewer& viewer) {
  auto* gl_widget = qobject_cast<QGLWidget*>(viewer.getGLWidget());  // SoQt 1.6 draws into a QGLWidget
  if (gl_widget == nullptr || !gl_widget->isValid()) return {};
  gl_widget->makeCurrent();
  viewer.getSceneManager()->render();             // into the back buffer, no swap
  QImage picture = gl_widget->grabFrameBuffer();  // reads the buffer just drawn
  gl_widget->doneCurrent();
  return picture;
}

QImage grabWindowWithScene(QWidget& window, const SoQtViewer& viewer) {
  const QImage scene = grabViewer(viewer);
  if (scene.isNull()) return {};
  QImage picture = window.grab().toImage().convertToFormat(QImage::Format_RGB32);
  QWidget* gl_widget = viewer.getGLWidget();
  const QPoint at = gl_widget->mapTo(&window, QPoint(0, 0));
  QPainter painter(&picture);
  // grab() renders at the device pixel ratio; draw the scene over the GL widget's logical rectangle.
  painter.drawImage(QRect(at, gl_widget->size()), scene);
  painter.end();
  return picture;
}

}  // namespace aramis::gui
