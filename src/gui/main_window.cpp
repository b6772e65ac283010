#include "main_window.hpp"

#include <Inventor/Qt/viewers/SoQtExaminerViewer.h>
#include <Inventor/actions/SoBoxHighlightRenderAction.h>
#include <Inventor/actions/SoSearchAction.h>
#include <Inventor/nodes/SoDirectionalLight.h>
#include <Inventor/nodes/SoPerspectiveCamera.h>
#include <Inventor/nodes/SoSelection.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoSwitch.h>
#include <cmath>

#include <QActionGroup>
#include <QDockWidget>
#include <QFileDialog>
#include <QGuiApplication>
#include <QKeySequence>
#include <QLabel>
#include <QMenuBar>
#include <QScreen>
#include <QStatusBar>
#include <QToolBar>

#include "aramis/control/control_unit.hpp"
#include "aramis/view/so_setup_view.hpp"
#include "device_widgets.hpp"
#include "endoscope_video.hpp"
#include "endoscope_view.hpp"
#include "robot_widget.hpp"
#include "scene_browser.hpp"
#include "scene_object_tracker.hpp"
#include "scene_snapshot.hpp"
#include "so_console_views.hpp"

namespace aramis::gui {

namespace {

constexpr int kWindowWidth = 1200;
constexpr int kWindowHeight = 800;

bool below(SoNode* root, SoNode* node) {
  SoSearchAction search;
  search.setNode(node);
  search.setSearchingAll(TRUE);
  search.apply(root);
  return search.getPath() != nullptr;
}

SoQtViewer::StereoType coinStereo(StereoMode mode) {
  switch (mode) {
    case StereoMode::Off: return SoQtViewer::STEREO_NONE;
    case StereoMode::Anaglyph: return SoQtViewer::STEREO_ANAGLYPH;
    case StereoMode::QuadBuffer: return SoQtViewer::STEREO_QUADBUFFER;
    case StereoMode::InterleavedRows: return SoQtViewer::STEREO_INTERLEAVED_ROWS;
    case StereoMode::InterleavedColumns: return SoQtViewer::STEREO_INTERLEAVED_COLUMNS;
  }
  return SoQtViewer::STEREO_NONE;
}

}  // namespace

MainWindow::MainWindow(std::unique_ptr<SetUpModel> model, QWidget* parent)
    : QMainWindow(parent),
      model_(std::move(model)),
      setup_view_(std::make_unique<view::SoSetupView>(model_->setup())),
      collision_view_(std::make_unique<SoCollisionBoxesView>()),
      collision_model_(model_->setup()) {
  setWindowTitle(QString::fromUtf8("ARAMIS — simulation"));
  buildScene();

  auto* central = new QWidget(this);
  setCentralWidget(central);
  viewer_ = new SoQtExaminerViewer(central);
  viewer_->setBackgroundColor(SbColor(0.16f, 0.19f, 0.23f));
  viewer_->setFeedbackVisibility(false);
  viewer_->setGLRenderAction(new SoBoxHighlightRenderAction(viewer_->getViewportRegion()));
  viewer_->setSceneGraph(stage_);  // uses the stage's camera
  viewer_->redrawOnSelectionChange(stage_);
  viewer_->getHeadlight()->intensity = 0.6f;  // the set-up view brings the room lights
  viewer_->saveHomePosition();                // the viewer's Home button returns to the overview
  // The 3D view's context menu is the one of the selected item (SoQt's own viewer menu is off).
  viewer_->setPopupMenuEnabled(FALSE);
  viewer_->getGLWidget()->setContextMenuPolicy(Qt::CustomContextMenu);
  connect(viewer_->getGLWidget(), &QWidget::customContextMenuRequested, this,
          [this](const QPoint& at) { browser_->showContextMenu(viewer_->getGLWidget()->mapToGlobal(at)); });

  browser_ = new SceneBrowser(stage_, objects_, this);
  scene_objects_ = std::make_unique<SceneObjectTracker>(stage_, objects_);
  scene_objects_->setOnChange([this](const collision::SceneObjects& objects) { sceneObjectsChanged(objects); });
  browser_->setItemMenuHook([this](SoNode* node, QMenu& menu) { addDeviceMenuEntries(node, menu); });
  buildMenus();
  auto* browser_dock = new QDockWidget(tr("Scene browser"), this);
  browser_dock->setObjectName("scene_browser_dock");
  browser_dock->setWidget(browser_);
  addDockWidget(Qt::LeftDockWidgetArea, browser_dock);
  panels_menu_->addAction(browser_dock->toggleViewAction());

  status_model_ = new QLabel(this);
  statusBar()->addPermanentWidget(status_model_);
  statusBar()->showMessage(QString("Set-up '%1': %2 robots, %3 PHANToMs")
                               .arg(QString::fromStdString(model_->setup().name))
                               .arg(model_->setup().tracks.size())
                               .arg(model_->phantomCount()));
  resize(kWindowWidth, kWindowHeight);

  connect(&update_timer_, &QTimer::timeout, this, [this] { updateGUI(); });
  update_timer_.start(kUpdatePeriodMs);
  updateGUI();
}

MainWindow::~MainWindow() {
  update_timer_.stop();
  delete endoscope_;  // its GL context and its references into the stage go first
  endoscope_ = nullptr;
  SoGLRenderAction* action = viewer_->getGLRenderAction();
  delete viewer_;  // a SoQt component, not a QObject: before Qt deletes its parent widget
  delete action;
  delete browser_;  // holds references into the stage
  browser_ = nullptr;
  scene_objects_.reset();  // so does the tracker
  // The other docks (panels, device widgets) too, before the stage: panel previews hang under its overlay.
  for (QDockWidget* dock : findChildren<QDockWidget*>(QString(), Qt::FindDirectChildrenOnly)) delete dock;
  docks_.clear();
  stage_->deselectAll();  // selected paths reference the stage itself: without this it is never freed
  stage_->unref();
}

void MainWindow::buildScene() {
  stage_ = new SoSelection;
  stage_->ref();
  stage_->setName("stage");
  stage_->policy = SoSelection::SHIFT;
  stage_->addChild(view::makeOverviewCamera(model_->setup(), static_cast<float>(kWindowWidth) / kWindowHeight));
  stage_->addChild(setup_view_->root());
  for (std::size_t i = 0; i < model_->phantomCount(); ++i) {
    const PhantomState p = model_->phantom(i);
    phantom_views_.push_back(std::make_unique<SoPhantomView>(p.name, p.basis_T_p));
    stage_->addChild(phantom_views_.back()->root());
  }
  stage_->addChild(collision_view_->root());
  objects_ = new SoSeparator;
  objects_->setName("scene_objects");
  stage_->addChild(objects_);
  overlay_ = new SoSeparator;
  overlay_->setName("overlay");
  stage_->addChild(overlay_);
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&Open scene..."), this, [this] {
    const QString f =
        QFileDialog::getOpenFileName(this, tr("Open scene"), {}, tr("Open Inventor (*.iv);;All files (*)"));
    if (!f.isEmpty() && !browser_->loadScene(f)) statusBar()->showMessage(browser_->message());
  });
  file->addAction(tr("&Save scene..."), this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Save scene"), {}, tr("Open Inventor (*.iv)"));
    if (!f.isEmpty()) {
      browser_->saveScene(f);
      statusBar()->showMessage(browser_->message());
    }
  });
  file->addAction(tr("&Import VRML / Inventor file..."), this, [this] {
    const QString f =
        QFileDialog::getOpenFileName(this, tr("Import"), {}, tr("VRML / Open Inventor (*.wrl *.iv);;All files (*)"));
    if (!f.isEmpty()) {
      browser_->importFile(f);
      statusBar()->showMessage(browser_->message());
    }
  });
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"));
  quit->setShortcut(QKeySequence::Quit);
  connect(quit, &QAction::triggered, this, &QWidget::close);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));  // the selected item's context menu
  connect(edit, &QMenu::aboutToShow, this, [this, edit] {
    edit->clear();
    browser_->fillContextMenu(*edit);
  });

  QMenu* view = menuBar()->addMenu(tr("&View"));
  boxes_action_ = view->addAction(tr("&Collision boxes"));
  boxes_action_->setCheckable(true);
  connect(boxes_action_, &QAction::toggled, this, [this](bool on) { setCollisionBoxesVisible(on); });
  view->addAction(tr("&Home"), this, [this] { viewer_->resetToHomePosition(); });
  view->addAction(tr("&Endoscope"), this, [this] { openEndoscopeView(); });
  // The endoscope's view full screen on a chosen screen (the console's 3D screen is usually the second).
  QMenu* endo_full = view->addMenu(tr("Endoscope &full screen"));
  connect(endo_full, &QMenu::aboutToShow, this, [this, endo_full] {
    endo_full->clear();
    const QList<QScreen*> screens = QGuiApplication::screens();
    for (int i = 0; i < screens.size(); ++i)
      endo_full->addAction(QString("Screen %1 (%2)").arg(i + 1).arg(screens[i]->name()), this,
                           [this, screen = screens[i]] { openEndoscopeView()->showFullScreenOn(screen); });
  });
  QMenu* stereo = view->addMenu(tr("&Stereo"));
  auto* stereo_group = new QActionGroup(this);
  for (const StereoMode mode : {StereoMode::Off, StereoMode::Anaglyph, StereoMode::QuadBuffer,
                                StereoMode::InterleavedRows, StereoMode::InterleavedColumns}) {
    QAction* a = stereo->addAction(QString::fromLatin1(toString(mode)));
    a->setCheckable(true);
    a->setChecked(mode == StereoMode::Off);
    stereo_group->addAction(a);
    connect(a, &QAction::triggered, this, [this, mode] {
      if (!setStereo(mode))
        statusBar()->showMessage(QString("Stereo mode %1 is not available here").arg(toString(mode)));
    });
    stereo_actions_[mode] = a;
  }

  QMenu* devices = menuBar()->addMenu(tr("&Devices"));
  for (const model::Track& t : model_->setup().tracks) {
    const QString name = QString("%1 (track %2)").arg(QString::fromStdString(t.name)).arg(t.id);
    devices->addAction(tr("Robot %1...").arg(name), this, [this, id = t.id] { openRobotWidget(id); });
    devices->addAction(tr("Instrument %1...").arg(name), this, [this, id = t.id] { openInstrumentWidget(id); });
  }
  devices->addSeparator();
  for (std::size_t i = 0; i < model_->phantomCount(); ++i)
    devices->addAction(tr("PHANToM %1...").arg(QString::fromStdString(model_->phantom(i).name)), this,
                       [this, i] { openPhantomWidget(i); });
  devices->addSeparator();
  QAction* servos = devices->addAction(tr("&Servos on"));
  servos->setCheckable(true);
  servos->setChecked(model_->servosOn());
  connect(servos, &QAction::toggled, this, [this](bool on) { model_->setServos(on); });
  connect(devices, &QMenu::aboutToShow, this, [this, servos] {
    const QSignalBlocker block(servos);
    servos->setChecked(model_->servosOn());
  });

  panels_menu_ = menuBar()->addMenu(tr("&Panels"));
  buildEmergencyStop();
}

// The e-stop is always at hand: a red action on a toolbar that cannot be moved or closed, and Ctrl+Space from
// anywhere in the window. It stops every robot through the unit's central stop (docs/control.md).
void MainWindow::buildEmergencyStop() {
  QToolBar* bar = addToolBar(tr("Emergency stop"));
  bar->setObjectName("estop-toolbar");
  bar->setMovable(false);
  bar->toggleViewAction()->setEnabled(false);
  estop_action_ = bar->addAction(tr("EMERGENCY STOP"));
  estop_action_->setObjectName("estop");
  estop_action_->setShortcut(QKeySequence(QStringLiteral("Ctrl+Space")));
  estop_action_->setShortcutContext(Qt::WindowShortcut);
  connect(estop_action_, &QAction::triggered, this, [this] { emergencyStop(); });
  if (QWidget* button = bar->widgetForAction(estop_action_))
    button->setStyleSheet("background: #c02020; color: white; font-weight: bold; padding: 4px 12px;");
}

void MainWindow::emergencyStop() {
  if (control::ControlUnit* unit = model_->controlUnit()) unit->emergencyStop("emergency stop (toolbar)");
  statusBar()->showMessage(tr("EMERGENCY STOP"));
}

void MainWindow::addDeviceMenuEntries(SoNode* node, QMenu& menu) {
  for (const int id : setup_view_->trackIds()) {
    if (!below(setup_view_->robot(id).root(), node)) continue;
    menu.addAction(tr("Robot %1...").arg(id), this, [this, id] { openRobotWidget(id); });
    menu.addAction(tr("Instrument %1...").arg(id), this, [this, id] { openInstrumentWidget(id); });
  }
  for (std::size_t i = 0; i < phantom_views_.size(); ++i)
    if (below(phantom_views_[i]->root(), node))
      menu.addAction(tr("PHANToM %1...").arg(QString::fromStdString(model_->phantom(i).name)), this,
                     [this, i] { openPhantomWidget(i); });
  QAction* boxes = menu.addAction(tr("Collision boxes"));
  boxes->setCheckable(true);
  boxes->setChecked(collision_view_->visible());
  connect(boxes, &QAction::toggled, this, [this](bool on) { setCollisionBoxesVisible(on); });
}

QDockWidget* MainWindow::dockFor(const QString& key, const QString& title, QWidget* widget) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(key);
  dock->setWidget(widget);
  addDockWidget(Qt::RightDockWidgetArea, dock);
  docks_[key] = dock;
  return dock;
}

QDockWidget* MainWindow::addPanel(const QString& title, QWidget* panel, Qt::DockWidgetArea area) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(title);
  dock->setWidget(panel);
  addDockWidget(area, dock);
  panels_menu_->addAction(dock->toggleViewAction());
  return dock;
}

kinematics::Joints MainWindow::trackJoints(int track_id) const { return model_->track(track_id).measured; }

QRobotWidget* MainWindow::openRobotWidget(int track_id) {
  const QString key = QString("robot_%1").arg(track_id);
  if (const auto it = robot_widgets_.find(track_id); it != robot_widgets_.end()) {
    docks_.at(key)->show();
    docks_.at(key)->raise();
    return it->second;
  }
  auto* widget = new QRobotWidget(*model_, track_id);
  robot_widgets_[track_id] = widget;
  dockFor(key, tr("Robot %1").arg(track_id), widget);
  return widget;
}

QInstrumentWidget* MainWindow::openInstrumentWidget(int track_id) {
  const QString key = QString("instrument_%1").arg(track_id);
  if (const auto it = instrument_widgets_.find(track_id); it != instrument_widgets_.end()) {
    docks_.at(key)->show();
    docks_.at(key)->raise();
    return it->second;
  }
  auto* widget = new QInstrumentWidget(*model_, track_id);
  instrument_widgets_[track_id] = widget;
  dockFor(key, tr("Instrument %1").arg(track_id), widget);
  return widget;
}

QPhantomWidget* MainWindow::openPhantomWidget(std::size_t index) {
  const QString key = QString("phantom_%1").arg(index);
  if (const auto it = phantom_widgets_.find(index); it != phantom_widgets_.end()) {
    docks_.at(key)->show();
    docks_.at(key)->raise();
    return it->second;
  }
  auto* widget = new QPhantomWidget(*model_, index);
  phantom_widgets_[index] = widget;
  dockFor(key, QString::fromStdString(model_->phantom(index).name), widget);
  return widget;
}

void MainWindow::setCollisionBoxesVisible(bool visible) {
  collision_view_->setVisible(visible);
  if (boxes_action_ != nullptr && boxes_action_->isChecked() != visible) {
    const QSignalBlocker block(boxes_action_);
    boxes_action_->setChecked(visible);
  }
  if (visible) updateCollisions();
}

bool MainWindow::setStereo(StereoMode mode) {
  const bool ok = viewer_->setStereoType(coinStereo(mode)) != FALSE;
  stereo_ = ok ? mode : StereoMode::Off;
  if (!ok) viewer_->setStereoType(SoQtViewer::STEREO_NONE);
  if (const auto it = stereo_actions_.find(stereo_); it != stereo_actions_.end()) it->second->setChecked(true);
  return ok;
}

void MainWindow::updateCollisions() {
  collision::TrackJoints joints = collision_model_.homeJoints();
  for (const int id : setup_view_->trackIds()) {
    if (id < 1 || id > collision::kMaxTracks) continue;
    const TrackState s = model_->track(id);
    joints[static_cast<std::size_t>(id - 1)] = {s.measured, armInstrumentJoints(s.instrument)};
  }
  collision_model_.check(joints, collision_report_);
  collision_view_->setBoxes(collision_model_.worldBoxes());
}

const collision::SceneObjects& MainWindow::sceneObjects() {
  scene_objects_->refresh();
  return scene_objects_->objects();
}

void MainWindow::sceneObjectsChanged(const collision::SceneObjects& objects) {
  collision_model_ = collision::SetUpCollisionModel(collision::withSceneObjects(model_->setup(), objects.objects()));
  model_->setSceneObjects(objects.objects());
  if (collision_view_->visible()) updateCollisions();
}

void MainWindow::showPreview(int track_id, const kinematics::Joints& q) {
  (void)model_->track(track_id);  // std::out_of_range for a track the set-up lacks
  Preview& p = previews_[track_id];
  p.q = q;
  p.since.start();
  setup_view_->setJoints(track_id, q);
}

void MainWindow::updateGUI() {
  for (const int id : setup_view_->trackIds()) {
    const auto preview = previews_.find(id);
    const bool previewing = preview != previews_.end() && preview->second.since.elapsed() < kPreviewHoldMs;
    const TrackState state = model_->track(id);
    setup_view_->setJoints(id, previewing ? preview->second.q : state.measured);
    // The instrument as measured: roll, wrist, the jaws' mean angle and their opening (docs/gui.md).
    setup_view_->setInstrumentJoints(id, armInstrumentJoints(state.instrument),
                                     std::abs(state.instrument.finger1_rad - state.instrument.finger2_rad));
  }
  for (std::size_t i = 0; i < phantom_views_.size(); ++i) {
    const PhantomState p = model_->phantom(i);
    phantom_views_[i]->setStylus(p.stylus.pose, p.stylus.button);
  }
  if (collision_view_->visible()) updateCollisions();
  if (endoscope_ != nullptr && endoscope_->isVisible()) endoscope_->refresh();
  for (auto& [id, w] : robot_widgets_) w->refresh();
  for (auto& [id, w] : instrument_widgets_) w->refresh();
  for (auto& [i, w] : phantom_widgets_) w->refresh();
  QString status = QString::fromStdString(model_->status());
  if (collision_view_->visible() && collision_report_.collision())
    status += QString(" | %1 colliding pairs").arg(collision_report_.pairs.size());
  status_model_->setText(status);
}

EndoscopeView* MainWindow::openEndoscopeView() {
  if (endoscope_ == nullptr) {
    endoscope_ = new EndoscopeView(stage_, *model_, this);
    endoscope_->setOverlay(console_overlay_);
    endoscope_->setVideo(EndoscopeVideo::openForSetUp(model_->setup()));  // where links.endoscope_video names it
  }
  endoscope_->show();
  endoscope_->raise();
  endoscope_->refresh();
  return endoscope_;
}

void MainWindow::setConsoleOverlay(const ConsoleOverlay& overlay) {
  const std::string run = console_overlay_.skill_run;
  console_overlay_ = overlay;
  if (console_overlay_.skill_run.empty()) console_overlay_.skill_run = run;
  if (endoscope_ != nullptr) endoscope_->setOverlay(console_overlay_);
}

void MainWindow::setRunState(const std::string& state) {
  console_overlay_.skill_run = state;
  if (endoscope_ != nullptr) endoscope_->setOverlay(console_overlay_);
}

QImage MainWindow::screenshot() { return grabWindowWithScene(*this, *viewer_); }

}  // namespace aramis::gui
