#include "main_window.hpp"

#include <Inventor/Qt/viewers/SoQtExaminerViewer.h>
#include <Inventor/nodes/SoDirectionalLight.h>
#include <Inventor/nodes/SoPerspectiveCamera.h>
#include <Inventor/nodes/SoSeparator.h>
#include <QKeySequence>
#include <QLabel>
#include <QMenuBar>
#include <QStatusBar>

#include "aramis/view/so_setup_view.hpp"
#include "scene_snapshot.hpp"

namespace aramis::gui {

namespace {

constexpr int kUpdatePeriodMs = 33;  // views pull the model state at 30 Hz
constexpr int kWindowWidth = 1200;
constexpr int kWindowHeight = 800;

}  // namespace

MainWindow::MainWindow(const SetUp& setup, QWidget* parent)
    : QMainWindow(parent),
      setup_(setup),
      motion_(setup_),
      setup_view_(std::make_unique<view::SoSetupView>(setup_)),
      stage_(new SoSeparator) {
  setWindowTitle(QString::fromUtf8("ARAMIS — simulation"));
  buildMenus();

  stage_->ref();
  stage_->addChild(view::makeOverviewCamera(setup_, static_cast<float>(kWindowWidth) / kWindowHeight));
  stage_->addChild(setup_view_->root());

  auto* central = new QWidget(this);
  setCentralWidget(central);
  viewer_ = new SoQtExaminerViewer(central);
  viewer_->setBackgroundColor(SbColor(0.16f, 0.19f, 0.23f));
  viewer_->setFeedbackVisibility(false);
  viewer_->setSceneGraph(stage_);             // uses the stage's camera
  viewer_->getHeadlight()->intensity = 0.6f;  // the set-up view brings the room lights
  viewer_->saveHomePosition();                // the viewer's Home button returns to the overview

  status_time_ = new QLabel(this);
  statusBar()->addPermanentWidget(status_time_);
  statusBar()->showMessage(QString("Simulated set-up '%1': %2 robots (demo motion)")
                               .arg(QString::fromStdString(setup_.name))
                               .arg(setup_.tracks.size()));
  resize(kWindowWidth, kWindowHeight);

  connect(&update_timer_, &QTimer::timeout, this, [this] { updateGUI(); });
  clock_.start();
  update_timer_.start(kUpdatePeriodMs);
  updateGUI();
}

MainWindow::~MainWindow() {
  update_timer_.stop();
  delete viewer_;  // a SoQt component, not a QObject: before Qt deletes its parent widget
  stage_->unref();
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* quit = file->addAction(tr("&Quit"));
  quit->setShortcut(QKeySequence::Quit);
  connect(quit, &QAction::triggered, this, &QWidget::close);
}

void MainWindow::updateGUI() {
  motion_.advanceTo(static_cast<double>(clock_.elapsed()) * 1e-3);
  for (const int id : motion_.trackIds()) setup_view_->setJoints(id, motion_.joints(id));
  status_time_->setText(QString("t = %1 s").arg(motion_.time(), 0, 'f', 1));
}

QImage MainWindow::screenshot() { return grabWindowWithScene(*this, *viewer_); }

}  // namespace aramis::gui
