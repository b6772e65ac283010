#pragma once
// The main window of the ARAMIS GUI (QSimulation, thesis 3.5): the 3D view of the operating room (SoQt
// examiner viewer over the set-up view, the console's PHANToMs, the collision boxes on demand, the user's
// scene objects and the panels' overlay), the scene browser dock, the device widgets and the panels.
// The views pull the model state on a timer (updateGUI): the models never know their views, and widgets
// talk to the models only through the SetUpModel interface (setup_model.hpp).
//
// Panels dock through addPanel(); they put previews and trajectory displays under overlayRoot() and read
// the joint state of each track through model() / trackJoints().
#include <map>
#include <memory>
#include <vector>

#include <QElapsedTimer>
#include <QImage>
#include <QMainWindow>
#include <QTimer>

#include "aramis/collision/collision_model.hpp"
#include "aramis/collision/scene_objects.hpp"
#include "command_line.hpp"
#include "console_overlay.hpp"
#include "setup_model.hpp"

class QAction;
class QDockWidget;
class QLabel;
class QMenu;
class SoNode;
class SoQtExaminerViewer;
class SoSelection;
class SoSeparator;

namespace aramis::view {
class SoSetupView;
}

namespace aramis::gui {

class EndoscopeView;
class QInstrumentWidget;
class QPhantomWidget;
class QRobotWidget;
class SceneBrowser;
class SceneObjectTracker;
class SoCollisionBoxesView;
class SoPhantomView;

class MainWindow : public QMainWindow {
 public:
  static constexpr int kUpdatePeriodMs = 33;  // updateGUI at 30 Hz

  // Coin must be initialised (SoQt::init) before.
  explicit MainWindow(std::unique_ptr<SetUpModel> model, QWidget* parent = nullptr);
  ~MainWindow() override;
  MainWindow(const MainWindow&) = delete;
  MainWindow& operator=(const MainWindow&) = delete;

  // ---- for the panels ----
  // Docks `panel` (the window takes ownership) with a toggle entry in the Panels menu; returns its dock.
  QDockWidget* addPanel(const QString& title, QWidget* panel, Qt::DockWidgetArea area);
  // A group in the 3D scene for previews and trajectory displays (drawn after the set-up, not editable in
  // the scene browser).
  SoSeparator* overlayRoot() const { return overlay_; }
  SetUpModel& model() { return *model_; }
  const SetUpModel& model() const { return *model_; }
  // The measured joints of a track (throws std::out_of_range for an unknown track).
  kinematics::Joints trackJoints(int track_id) const;
  // Shows a track's robot at `q` in the 3D view instead of the model's measured joints (a panel's preview or
  // replay: the view, never the robot) until kPreviewHoldMs pass without a new preview of that track.
  void showPreview(int track_id, const kinematics::Joints& q);
  static constexpr qint64 kPreviewHoldMs = 1500;

  // ---- views and widgets ----
  QRobotWidget* openRobotWidget(int track_id);
  QInstrumentWidget* openInstrumentWidget(int track_id);
  QPhantomWidget* openPhantomWidget(std::size_t index);
  void setCollisionBoxesVisible(bool visible);
  const SoCollisionBoxesView& collisionBoxes() const { return *collision_view_; }
  const collision::CollisionReport& collisionReport() const { return collision_report_; }
  // False when the GL context cannot do it (quad-buffer needs a stereo visual); the mode is then off.
  bool setStereo(StereoMode mode);
  StereoMode stereo() const { return stereo_; }

  SceneBrowser& sceneBrowser() { return *browser_; }
  // The scene browser's objects as collision obstacles, collected now (a change the node sensor has not yet
  // reported is taken in first). Every change goes to the collision-box view's model, to the robots' collision
  // gate (SetUpModel::setSceneObjects) and, through PanelContext::scene_objects, to the panels' checks.
  const collision::SceneObjects& sceneObjects();
  const view::SoSetupView& setupView() const { return *setup_view_; }
  const SoPhantomView& phantomView(std::size_t index) const { return *phantom_views_.at(index); }
  // The endoscope's view (the surgeon's view, View > Endoscope): created on first use and shown; it renders
  // sceneRoot() through the camera track's endoscope and is refreshed by updateGUI while visible.
  EndoscopeView* openEndoscopeView();
  EndoscopeView* endoscopeView() const { return endoscope_; }  // null until opened
  // The console's state drawn over the endoscope view (kept for a view opened later).
  // The console's part (masters, forces, e-stop) comes from the online panel; the skill-run line from the panel that
  // runs a plan on the robots (setRunState): each keeps the other's.
  void setConsoleOverlay(const ConsoleOverlay& overlay);
  void setRunState(const std::string& state);
  SoQtExaminerViewer& viewer() { return *viewer_; }
  SoSelection* sceneRoot() const { return stage_; }

  void updateGUI();  // timer slot: copy the models' state into the views and widgets
  // The toolbar's emergency stop (also Ctrl+Space): the running unit's central stop.
  void emergencyStop();
  QAction* emergencyStopAction() const { return estop_action_; }
  // The window with the current 3D scene (see scene_snapshot.hpp); null on failure.
  QImage screenshot();

 private:
  void buildScene();
  void buildMenus();
  void buildEmergencyStop();
  void addDeviceMenuEntries(SoNode* node, QMenu& menu);
  QDockWidget* dockFor(const QString& key, const QString& title, QWidget* widget);
  void updateCollisions();
  void sceneObjectsChanged(const collision::SceneObjects& objects);

  std::unique_ptr<SetUpModel> model_;
  std::unique_ptr<view::SoSetupView> setup_view_;
  std::vector<std::unique_ptr<SoPhantomView>> phantom_views_;
  std::unique_ptr<SoCollisionBoxesView> collision_view_;
  collision::SetUpCollisionModel collision_model_;
  collision::CollisionReport collision_report_;
  SoSelection* stage_ = nullptr;    // camera, set-up, console, boxes, scene objects, overlay
  SoSeparator* objects_ = nullptr;  // the user's scene objects (scene browser)
  SoSeparator* overlay_ = nullptr;  // the panels' previews
  ConsoleOverlay console_overlay_;
  SoQtExaminerViewer* viewer_ = nullptr;
  EndoscopeView* endoscope_ = nullptr;
  SceneBrowser* browser_ = nullptr;
  std::unique_ptr<SceneObjectTracker> scene_objects_;  // of objects_
  QMenu* panels_menu_ = nullptr;
  QAction* boxes_action_ = nullptr;
  QAction* estop_action_ = nullptr;
  std::map<StereoMode, QAction*> stereo_actions_;
  StereoMode stereo_ = StereoMode::Off;
  std::map<QString, QDockWidget*> docks_;
  std::map<int, QRobotWidget*> robot_widgets_;
  std::map<int, QInstrumentWidget*> instrument_widgets_;
  std::map<std::size_t, QPhantomWidget*> phantom_widgets_;
  QLabel* status_model_ = nullptr;
  QTimer update_timer_;
  struct Preview {
    kinematics::Joints q;
    QElapsedTimer since;
  };
  std::map<int, Preview> previews_;  // by track
};

}  // namespace aramis::gui
