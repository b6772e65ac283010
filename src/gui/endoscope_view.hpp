#pragma once
// The endoscope's view (the surgeon's view, docs/gui.md "The endoscope view"): the main window's own scene
// graph (set-up, robots, instruments, console, scene objects, the panels' overlay; shared, not copied) seen
// through an SoPerspectiveCamera at the camera track's measured tip pose (kinematics::EndoscopeCamera), mono or in
// stereo, with the console overlay (ConsoleOverlay) drawn over each eye. The main window refreshes it from its
// update timer (MainWindow::updateGUI, kUpdatePeriodMs).
//
// Modes: mono; anaglyph (red left, cyan right); side by side (left | right, each eye half the width, for
// HMDs); quad-buffer (needs a stereo GL visual); interleaved rows / columns (stencil; needs a stencil buffer).
// setMode() returns false where the GL context cannot do a mode, and the view stays as it was. Stereo modes
// need a stereo endoscope (its instrument's `stereo_baseline`).
//
// Where the set-up names a real endoscope's video (links.endoscope_video, setVideo()), each eye shows its optic's
// camera image instead of the rendering (mono: the left optic), in every mode, with the same overlays; while the
// video is not live (lost, not yet delivering, not opened) the eyes show the rendering and the view says, over
// each eye, that this is the simulation and why (videoNotice()).
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <QImage>
#include <QSize>
#include <QString>
#include <QWidget>

#include "aramis/kinematics/arm_kinematics.hpp"
#include "aramis/kinematics/endoscope_camera.hpp"
#include "console_overlay.hpp"
#include "setup_model.hpp"

class QAction;
class QLabel;
class QScreen;
class SoGroup;

namespace aramis::gui {

enum class EndoscopeMode { Mono, Anaglyph, SideBySide, QuadBuffer, InterleavedRows, InterleavedColumns };
const char* toString(EndoscopeMode mode);

class EndoscopeCanvas;
class EndoscopeVideo;
struct EndoscopeScene;

class EndoscopeView : public QWidget {
 public:
  static constexpr int kDefaultWidth = 1024;
  static constexpr int kDefaultHeight = 576;

  // `scene_root`: the main window's scene (MainWindow::sceneRoot()); its children other than cameras are drawn.
  // Coin must be initialised. A top-level window unless `parent` embeds it.
  EndoscopeView(SoGroup* scene_root, const SetUpModel& model, QWidget* parent = nullptr);
  ~EndoscopeView() override;
  EndoscopeView(const EndoscopeView&) = delete;
  EndoscopeView& operator=(const EndoscopeView&) = delete;

  // The first track whose instrument has a `field_of_view`; 0 when the set-up has none (the view says so).
  int cameraTrack() const { return camera_track_; }
  bool hasCamera() const { return camera_track_ != 0; }
  // The camera at the measured joints of the last refresh(); empty without a camera.
  std::optional<kinematics::EndoscopeCamera> camera() const { return camera_; }

  bool setMode(EndoscopeMode mode);
  EndoscopeMode mode() const { return mode_; }
  // The distance of the optics (mm); the instrument's stereo_baseline, 0 for a mono endoscope. Tests vary it.
  void setBaselineMm(double baseline_mm);
  double baselineMm() const { return baseline_mm_; }

  // The real endoscope's video (EndoscopeVideo::openForSetUp); null: the rendering only. Polled by refresh().
  void setVideo(std::unique_ptr<EndoscopeVideo> video);
  const EndoscopeVideo* video() const { return video_.get(); }
  // The eyes show the video (as of the last refresh()).
  bool showsVideo() const { return video_live_; }
  // What the view says over the simulation while the video is set but not live; "" otherwise.
  const QString& videoNotice() const { return video_notice_; }

  void setOverlay(const ConsoleOverlay& overlay);
  const ConsoleOverlay& overlay() const { return overlay_; }
  bool estopBannerShown() const { return hasCamera() && overlay_.estop; }

  // The camera from the model's measured joints (robot and instrument), then a repaint.
  void refresh();
  // A frame rendered now and read back, at the canvas' size (side by side: left | right); null without a camera.
  QImage grabFrame();
  // The size of one eye's image in pixels (half the width side by side).
  QSize eyeSize() const;
  // Renders `frames` frames as fast as it can (refresh, render, finish, swap); each one's time in ms.
  std::vector<double> benchFrames(int frames);
  // GL_RENDERER of the canvas' context ("" without a camera).
  std::string glRenderer();

  // Full screen on `screen` (null: the primary one); showNormal() leaves it.
  void showFullScreenOn(QScreen* screen);
  // The second screen when there is one (the console's 3D screen), else the primary one.
  static QScreen* preferredScreen();
  QAction* fullScreenAction() const { return full_screen_action_; }

 private:
  friend class EndoscopeCanvas;
  void buildActions();
  void placeCamera(kinematics::Eye eye, double aspect);
  void paintFrame();                                         // GL context current
  void drawEye(kinematics::Eye eye, const QRect& viewport);  // the video's image while it is live, else the rendering
  void renderEye(kinematics::Eye eye, const QRect& viewport);
  void drawVideoEye(bool right, const QRect& viewport);
  unsigned int videoTexture(bool right);  // the eye's image as a texture, uploaded again when a frame came
  void pollVideo();
  void renderStereo();
  void drawOverlay(const QRect& viewport);
  int glQuery(unsigned int what);
  bool useCanvas(bool stereo);
  void releaseCanvas();  // glGetIntegerv / glGetBooleanv in the canvas' context; 0 without one

  const SetUpModel& model_;
  int camera_track_ = 0;
  double fov_deg_ = 0.0;
  double baseline_mm_ = 0.0;
  std::optional<kinematics::ArmKinematics> arm_;
  std::optional<kinematics::EndoscopeCamera> camera_;
  std::unique_ptr<EndoscopeScene> scene_;
  EndoscopeCanvas* canvas_ = nullptr;
  QLabel* no_camera_ = nullptr;
  EndoscopeMode mode_ = EndoscopeMode::Mono;
  ConsoleOverlay overlay_;
  std::unique_ptr<EndoscopeVideo> video_;
  bool video_live_ = false;
  QString video_notice_;
  bool overlay_dirty_ = true;
  QAction* full_screen_action_ = nullptr;
  std::map<EndoscopeMode, QAction*> mode_actions_;
};

}  // namespace aramis::gui
