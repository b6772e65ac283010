#include "panel_docking.hpp"

#include <Inventor/SbBox.h>
#include <Inventor/SbViewportRegion.h>
#include <Inventor/actions/SoGetBoundingBoxAction.h>
#include <Inventor/nodes/SoSeparator.h>

#include <QDockWidget>
#include <QStatusBar>
#include <vector>

#include "main_window.hpp"
#include "panels/devices_panel.hpp"
#include "panels/keyframe_editor.hpp"
#include "panels/learning_panel.hpp"
#include "panels/online_panel.hpp"
#include "panels/panel_context.hpp"
#include "panels/skill_apply_panel.hpp"
#include "panels/study_panel.hpp"
#include "panels/task_editor.hpp"
#include "scene_browser.hpp"

namespace aramis::gui {

namespace {

SkillApplyPanel* skillApplyPanel(MainWindow& window, const PanelContext& context) {
  auto* panel = new SkillApplyPanel(context);
  panel->setObstacleSource([&window] { return sceneObjectObstacles(window); });
  return panel;
}

}  // namespace

PanelContext panelContext(MainWindow& window, storage::Store& store) {
  const SetUp& setup = window.model().setup();
  return PanelContext{
      setup,
      store,
      window.overlayRoot(),
      [&window](int track, const kin::ArmJoints& joints) { window.showPreview(track, joints.robot); },
      [&window](int track) -> std::optional<kin::Pose> {
        const kin::ArmJoints joints{window.model().track(track).measured, {}};
        return kin::Pose::fromTransform(window.model().setup().track(track).kinematics().tipPose(joints));
      },
      [&window](const std::string& message) { window.statusBar()->showMessage(QString::fromStdString(message)); },
      &window.model()};
}

std::vector<SceneObstacle> sceneObjectObstacles(MainWindow& window) {
  std::vector<SceneObstacle> out;
  SoSeparator* objects = window.sceneBrowser().editableRoot();
  for (int i = 0; i < objects->getNumChildren(); ++i) {
    SoGetBoundingBoxAction box{SbViewportRegion()};
    box.apply(objects->getChild(i));  // the scene objects' group has no transform above it in the stage
    const SbBox3f b = box.getBoundingBox();
    if (b.isEmpty()) continue;
    float x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0, z1 = 0;
    const auto d = [](float v) { return static_cast<double>(v); };
    b.getBounds(x0, y0, z0, x1, y1, z1);
    SceneObstacle o;
    o.type = SceneObstacle::Type::Box;
    o.center_mm = kin::Vector3(0.5 * (d(x0) + d(x1)), 0.5 * (d(y0) + d(y1)), 0.5 * (d(z0) + d(z1)));
    o.half_mm = kin::Vector3(0.5 * (d(x1) - d(x0)), 0.5 * (d(y1) - d(y0)), 0.5 * (d(z1) - d(z0)));
    out.push_back(o);
  }
  return out;
}

void dockPanels(MainWindow& window, storage::Store& store, const std::string& store_url) {
  PanelContext context = panelContext(window, store);
  context.store_url = store_url;
  // One tabbed dock on the right, closed at start so that the 3D view has the window; the Panels menu opens it.
  auto* online = new OnlinePanel(context);
  QDockWidget* first = window.addPanel(QObject::tr("Online"), online, Qt::RightDockWidgetArea);
  // The study panel hands each run to the online panel's master console.
  auto* study = new StudyPanel(
      context, [online](const teleop::Program& program, const std::string& data_set, RunStored on_stored) {
        online->prepareRun(program, data_set, std::move(on_stored));
      });
  std::vector<QDockWidget*> docks{first};
  QDockWidget* devices = window.addPanel(QObject::tr("Devices"), new DevicesPanel(context), Qt::RightDockWidgetArea);
  for (QDockWidget* dock :
       {devices, window.addPanel(QObject::tr("Key-frames"), new KeyFrameEditor(context), Qt::RightDockWidgetArea),
        window.addPanel(QObject::tr("Study"), study, Qt::RightDockWidgetArea),
        window.addPanel(QObject::tr("Trajectories and learning"), new LearningPanel(context), Qt::RightDockWidgetArea),
        window.addPanel(QObject::tr("Apply skill"), skillApplyPanel(window, context), Qt::RightDockWidgetArea),
        window.addPanel(QObject::tr("Task editor"), new TaskEditor, Qt::RightDockWidgetArea)}) {
    window.tabifyDockWidget(first, dock);
    docks.push_back(dock);
  }
  first->raise();
  for (QDockWidget* dock : docks) dock->hide();
  // A set-up with real devices starts disconnected: the devices view is where the user connects them.
  if (window.model().launcher() != nullptr && !window.model().servosOn()) {
    devices->show();
    devices->raise();
  }
}

}  // namespace aramis::gui
