#include "panel_docking.hpp"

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

namespace aramis::gui {

PanelContext panelContext(MainWindow& window, storage::Store& store) {
  const model::SetUp& setup = window.model().setup();
  return PanelContext{
      setup,
      store,
      window.overlayRoot(),
      [&window](int track, const kinematics::ArmJoints& joints) { window.showPreview(track, joints.robot); },
      [&window](int track) -> std::optional<kinematics::Pose> {
        const kinematics::ArmJoints joints{window.model().track(track).measured, {}};
        return kinematics::Pose::fromTransform(window.model().setup().track(track).kinematics().tipPose(joints));
      },
      [&window](const std::string& message) { window.statusBar()->showMessage(QString::fromStdString(message)); },
      &window.model(),
      [&window]() -> const collision::SceneObjects* { return &window.sceneObjects(); },
      {},
      [&window](const ConsoleOverlay& overlay) { window.setConsoleOverlay(overlay); },
      [&window](const std::string& state) { window.setRunState(state); }};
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
        window.addPanel(QObject::tr("Apply skill"), new SkillApplyPanel(context), Qt::RightDockWidgetArea),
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
