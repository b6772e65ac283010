#pragma once
// The main window of the ARAMIS GUI: the 3D view of the set-up (SoQt examiner
// viewer), a File menu and a status bar. The views pull model state on a timer
// (thesis 3.5, updateGUI): the models never know their views.
#include <memory>

#include <QElapsedTimer>
#include <QImage>
#include <QMainWindow>
#include <QTimer>

#include "aramis/model/setup.hpp"
#include "demo_motion.hpp"

class QLabel;
class SoQtExaminerViewer;
class SoSeparator;

namespace aramis::view {
class SoSetupView;
}

namespace aramis::gui {

class MainWindow : public QMainWindow {
 public:
  // Coin must be initialised (SoQt::init) before.
  explicit MainWindow(const SetUp& setup, QWidget* parent = nullptr);
  ~MainWindow() override;
  MainWindow(const MainWindow&) = delete;
  MainWindow& operator=(const MainWindow&) = delete;

  // The window with the current 3D scene (see scene_snapshot.hpp); null on failure.
  QImage screenshot();

 private:
  void buildMenus();
  void updateGUI();  // timer slot: advance the models, copy their state into the views

  SetUp setup_;
  DemoMotion motion_;
  std::unique_ptr<view::SoSetupView> setup_view_;
  SoSeparator* stage_ = nullptr;  // camera + set-up view; referenced while the window lives
  SoQtExaminerViewer* viewer_ = nullptr;
  QLabel* status_time_ = nullptr;
  QTimer update_timer_;
  QElapsedTimer clock_;
};

}  // namespace aramis::gui
