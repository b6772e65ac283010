// A real endoscope's video in the endoscope view (src/gui/endoscope_video.hpp) without a camera: the view is fed
// two synthetic optics (a reddish left image, a greenish right one, each with a white marker at its own place) and
// the grabbed frame shows them in mono (the left optic) and side by side (left | right) at the rendering's field,
// with the console overlay painted over each eye; a lost camera gives the rendered simulation with the notice
// that says so, and the video comes back with the camera's next frame. Screenshots gui_endoscope_video_*.png.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <utility>

#include <QApplication>
#include <QColor>
#include <QImage>
#include <QPainter>
#include <QTest>

#include "aramis/model/setup.hpp"
#include "endoscope_video.hpp"
#include "endoscope_view.hpp"
#include "main_window.hpp"
#include "overlay_painter.hpp"
#include "room_setup_model.hpp"

namespace aramis::gui {
namespace {

const std::filesystem::path kVideoArtifacts = ARAMIS_GUI_ARTIFACTS;

// An optic whose frames the test sets; lost on demand.
class SyntheticOptic final : public VideoSource {
 public:
  explicit SyntheticOptic(QImage image) : image_(std::move(image)) {}
  bool poll() override { return std::exchange(fresh_, false) && !lost_; }
  const QImage& image() const override { return image_; }
  bool lost() const override { return lost_; }
  std::string fault() const override { return lost_ ? "test optic: no frame for 500 ms" : ""; }
  void setLost(bool lost) {
    lost_ = lost;
    fresh_ = !lost;
  }

 private:
  QImage image_;
  bool lost_ = false;
  bool fresh_ = true;
};

constexpr QRgb kLeftColour = qRgb(190, 90, 70);
constexpr QRgb kRightColour = qRgb(70, 170, 120);
constexpr int kImageW = 640, kImageH = 360;
const QRect kLeftMarker(260, 60, 40, 40);  // in image pixels; near the centre, so that side by side shows them
const QRect kRightMarker(340, 260, 40, 40);

QImage opticImage(QRgb colour, const QRect& marker) {
  QImage image(kImageW, kImageH, QImage::Format_RGB888);
  image.fill(colour);
  QPainter p(&image);
  p.fillRect(marker, Qt::white);
  return image;
}

int channelDistance(QRgb a, QRgb b) {
  return std::max({std::abs(qRed(a) - qRed(b)), std::abs(qGreen(a) - qGreen(b)), std::abs(qBlue(a) - qBlue(b))});
}

bool near(QRgb a, QRgb b) { return channelDistance(a, b) <= 3; }

std::string name(QRgb c) { return QColor(c).name().toStdString(); }

// Where image pixel `p` of an optic lands in the eye starting at x0 (the view's fit: the eye's height).
QPoint onScreen(const QPoint& p, const QSize& eye, int x0) {
  const EyeImageFit fit = fitToEyeHeight(QSize(kImageW, kImageH), QRect(QPoint(0, 0), eye));
  const double shown_w = (fit.u1 - fit.u0) * kImageW;
  const double x = fit.rect.x() + (p.x() + 0.5 - fit.u0 * kImageW) * fit.rect.width() / shown_w;
  const double y = fit.rect.y() + (p.y() + 0.5) * fit.rect.height() / kImageH;
  return {x0 + static_cast<int>(x), static_cast<int>(y)};
}

struct VideoFixture {
  std::unique_ptr<MainWindow> window;
  EndoscopeView* view = nullptr;
  SyntheticOptic* left = nullptr;   // owned by the view's EndoscopeVideo
  SyntheticOptic* right = nullptr;  // owned by the view's EndoscopeVideo
};

VideoFixture videoFixture() {
  VideoFixture f;
  f.window = std::make_unique<MainWindow>(
      std::make_unique<OfflineSetUpModel>(aramis::model::SetUp::loadNamed("default"), loadConsole()));
  f.window->show();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(f.window.get()));
  f.view = f.window->openEndoscopeView();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(f.view));
  EXPECT_EQ(f.view->video(), nullptr) << "the default set-up names no endoscope video";
  auto left = std::make_unique<SyntheticOptic>(opticImage(kLeftColour, kLeftMarker));
  auto right = std::make_unique<SyntheticOptic>(opticImage(kRightColour, kRightMarker));
  f.left = left.get();
  f.right = right.get();
  f.view->setVideo(std::make_unique<EndoscopeVideo>(std::move(left), std::move(right)));
  QApplication::processEvents();
  return f;
}

void keep(const QImage& picture, const std::string& file) {
  std::filesystem::create_directories(kVideoArtifacts);
  EXPECT_TRUE(picture.save(QString::fromStdString((kVideoArtifacts / (file + ".png")).string()), "PNG"));
}

ConsoleOverlay testOverlay() {
  ConsoleOverlay o;
  const double threshold = kinematics::deg2rad(10.0);
  o.masters.push_back({"phantom-right", 1, "engaged", kinematics::deg2rad(3.0), threshold, 0.4});
  o.masters.push_back({"phantom-left", 2, "aligning", kinematics::deg2rad(30.0), threshold, 1.2});
  o.instrument_force_n = {{1, 0.8}, {2, 2.4}};
  o.estop = true;
  o.skill_run = "knot: step 2 of 5";
  return o;
}

// Pixels of `region` whose largest channel differs by more than 4 between the pictures.
int changedPixels(const QImage& a, const QImage& b, const QRect& region) {
  int n = 0;
  const QRect r = region.intersected(a.rect());
  for (int y = r.top(); y <= r.bottom(); ++y)
    for (int x = r.left(); x <= r.right(); ++x) n += channelDistance(a.pixel(x, y), b.pixel(x, y)) > 4;
  return n;
}

// The eye shows its optic: its colour at the image's middle, its marker where the optic has it, not the other's.
void expectEye(const QImage& picture, const QSize& eye, int x0, QRgb colour, const QRect& marker, const QRect& other,
               const std::string& what) {
  const QPoint middle = onScreen(QPoint(200, 180), eye, x0);
  EXPECT_TRUE(near(picture.pixel(middle), colour)) << what << ": " << name(picture.pixel(middle)) << " at ("
                                                   << middle.x() << ", " << middle.y() << "), not " << name(colour);
  const QPoint at = onScreen(marker.center(), eye, x0);
  EXPECT_TRUE(near(picture.pixel(at), qRgb(255, 255, 255)))
      << what << ": no marker at (" << at.x() << ", " << at.y() << "): " << name(picture.pixel(at));
  const QPoint not_at = onScreen(other.center(), eye, x0);
  EXPECT_TRUE(near(picture.pixel(not_at), colour)) << what << ": the other optic's marker shows";
}

TEST(EndoscopeVideo, MonoShowsTheLeftOpticAndSideBySideBothWithTheOverlayOverEachEye) {
  VideoFixture f = videoFixture();
  EndoscopeView& endo = *f.view;
  for (const EndoscopeMode mode : {EndoscopeMode::Mono, EndoscopeMode::SideBySide}) {
    ASSERT_TRUE(endo.setMode(mode));
    endo.setOverlay({});
    const QImage plain = endo.grabFrame();
    ASSERT_FALSE(plain.isNull());
    EXPECT_TRUE(endo.showsVideo()) << toString(mode);
    EXPECT_TRUE(endo.videoNotice().isEmpty()) << endo.videoNotice().toStdString();
    keep(plain, std::string("gui_endoscope_video_") + toString(mode));
    const QSize eye = endo.eyeSize();
    expectEye(plain, eye, 0, kLeftColour, kLeftMarker, kRightMarker, std::string(toString(mode)) + " left eye");
    if (mode == EndoscopeMode::SideBySide)
      expectEye(plain, eye, eye.width(), kRightColour, kRightMarker, kLeftMarker, "side by side right eye");

    const ConsoleOverlay o = testOverlay();
    endo.setOverlay(o);
    const QImage with = endo.grabFrame();
    keep(with, std::string("gui_endoscope_video_overlay_") + toString(mode));
    const OverlayLayout layout = layoutOverlay(o, eye);
    ASSERT_EQ(layout.cues.size(), 2U);
    const std::vector<int> eyes_x =
        mode == EndoscopeMode::Mono ? std::vector<int>{0} : std::vector<int>{0, eye.width()};
    for (const int x0 : eyes_x) {
      const QPoint shift(x0, 0);
      const QRgb aligned = with.pixel(layout.cues[0].center() + shift),
                 far = with.pixel(layout.cues[1].center() + shift);
      EXPECT_TRUE(near(aligned, cueColor(AlignmentCue::Aligned).rgb())) << "eye at " << x0 << ": " << name(aligned);
      EXPECT_TRUE(near(far, cueColor(AlignmentCue::Far).rgb())) << "eye at " << x0 << ": " << name(far);
      EXPECT_TRUE(near(with.pixel(QPoint(4, eye.height() / 20) + shift), estopColor().rgb()))
          << "eye at " << x0 << ": the E-STOP banner over the video";
      // The first master's text plate (right of its cue) darkens the video it lies on.
      const QRect plate(layout.cues[0].right() + 6, layout.cues[0].top(), 120, layout.cues[0].height());
      const int changed = changedPixels(plain, with, plate.translated(shift));
      EXPECT_GT(changed, plate.width() * plate.height() / 2) << "eye at " << x0 << ": the master's line is not drawn";
      // Clear of the overlay the video is untouched.
      const QPoint clear = onScreen(QPoint(200, 180), eye, x0);
      EXPECT_EQ(with.pixel(clear), plain.pixel(clear)) << "eye at " << x0;
    }
  }
}

TEST(EndoscopeVideo, ALostCameraShowsTheSimulationSayingSoAndTheVideoReturnsWithItsNextFrame) {
  VideoFixture f = videoFixture();
  EndoscopeView& endo = *f.view;
  ASSERT_TRUE(endo.setMode(EndoscopeMode::SideBySide));
  const QImage live = endo.grabFrame();
  ASSERT_TRUE(endo.showsVideo());
  const QSize eye = endo.eyeSize();
  f.right->setLost(true);
  const QImage lost = endo.grabFrame();
  keep(lost, "gui_endoscope_video_lost");
  EXPECT_FALSE(endo.showsVideo()) << "one optic lost: both eyes show the simulation (a pair, not half a pair)";
  const std::string notice = endo.videoNotice().toStdString();
  EXPECT_NE(notice.find("ENDOSCOPE VIDEO LOST"), std::string::npos) << notice;
  EXPECT_NE(notice.find("simulation"), std::string::npos) << notice;
  EXPECT_NE(notice.find("test optic: no frame for 500 ms"), std::string::npos) << "says why: " << notice;
  // The rendering, not the last video frame (frozen), in each eye; the notice over each.
  for (const int x0 : {0, eye.width()}) {
    const QPoint middle = onScreen(QPoint(200, 180), eye, x0);
    EXPECT_GT(channelDistance(lost.pixel(middle), live.pixel(middle)), 20)
        << "eye at " << x0 << ": still the video's " << name(lost.pixel(middle));
    const QRect plate = videoNoticeRect(endo.videoNotice(), eye).translated(x0, 0);
    int amber = 0;
    for (int y = plate.top(); y <= plate.bottom(); ++y)
      for (int x = plate.left(); x <= plate.right(); ++x) {
        const QRgb c = lost.pixel(x, y);
        amber += qRed(c) > 200 && qGreen(c) > 140 && qBlue(c) < 80;
      }
    EXPECT_GT(amber, 50) << "eye at " << x0 << ": no notice text in " << plate.width() << "x" << plate.height();
  }
  f.right->setLost(false);
  const QImage back = endo.grabFrame();
  EXPECT_TRUE(endo.showsVideo());
  EXPECT_TRUE(endo.videoNotice().isEmpty());
  expectEye(back, eye, eye.width(), kRightColour, kRightMarker, kLeftMarker, "right eye after the camera came back");
}

TEST(EndoscopeVideo, AnaglyphCombinesTheRedOfTheLeftOpticWithTheCyanOfTheRight) {
  VideoFixture f = videoFixture();
  ASSERT_TRUE(f.view->setMode(EndoscopeMode::Anaglyph));
  const QImage picture = f.view->grabFrame();
  keep(picture, "gui_endoscope_video_anaglyph");
  const QPoint middle = onScreen(QPoint(200, 180), f.view->eyeSize(), 0);
  const QRgb want = qRgb(qRed(kLeftColour), qGreen(kRightColour), qBlue(kRightColour));
  EXPECT_TRUE(near(picture.pixel(middle), want)) << name(picture.pixel(middle)) << ", not " << name(want);
}

TEST(EndoscopeVideo, AnOpticThatCannotBeOpenedIsReportedAndTheViewRenders) {
  hal::V4l2CameraConfig config;
  config.device = "/dev/null";
  config.key = "links.endoscope_video.left";
  std::unique_ptr<VideoSource> source = openV4l2Source(config);
  ASSERT_TRUE(source->lost());
  EXPECT_EQ(
      source->fault(),
      "links.endoscope_video.left: /dev/null: VIDIOC_QUERYCAP: not a V4L2 device (Inappropriate ioctl for device)");
  VideoFixture f = videoFixture();
  f.view->setVideo(std::make_unique<EndoscopeVideo>(std::move(source)));
  const QImage picture = f.view->grabFrame();
  keep(picture, "gui_endoscope_video_unopened");
  EXPECT_FALSE(f.view->showsVideo());
  const QString notice = f.view->videoNotice();
  EXPECT_NE(notice.toStdString().find("/dev/null: VIDIOC_QUERYCAP"), std::string::npos) << notice.toStdString();
  f.view->setVideo(nullptr);
  const QImage rendered = f.view->grabFrame();
  EXPECT_TRUE(f.view->videoNotice().isEmpty());
  const QRect plate = videoNoticeRect(notice, f.view->eyeSize());
  EXPECT_GT(changedPixels(picture, rendered, plate), plate.width() * plate.height() / 3)
      << "the notice is on screen over the rendering";
  const QPoint elsewhere(plate.center().x(), plate.top() / 2);
  EXPECT_EQ(picture.pixel(elsewhere), rendered.pixel(elsewhere)) << "the rest is the rendering";
}

TEST(EndoscopeVideo, TheOpticsImageFillsTheEyesHeightCroppedOrPillarboxed) {
  const EyeImageFit same = fitToEyeHeight(QSize(1280, 720), QRect(0, 0, 1024, 576));
  EXPECT_EQ(same.rect, QRect(0, 0, 1024, 576));
  EXPECT_DOUBLE_EQ(same.u0, 0.0);
  EXPECT_DOUBLE_EQ(same.u1, 1.0);
  const EyeImageFit half = fitToEyeHeight(QSize(1280, 720), QRect(512, 0, 512, 576));  // side by side, right eye
  EXPECT_EQ(half.rect, QRect(512, 0, 512, 576));
  EXPECT_DOUBLE_EQ(half.u0, 0.25);
  EXPECT_DOUBLE_EQ(half.u1, 0.75);
  const EyeImageFit narrow = fitToEyeHeight(QSize(640, 480), QRect(0, 0, 1024, 576));  // 4:3 optic, 16:9 eye
  EXPECT_EQ(narrow.rect, QRect(128, 0, 768, 576));
  EXPECT_DOUBLE_EQ(narrow.u0, 0.0);
  EXPECT_DOUBLE_EQ(narrow.u1, 1.0);
}

}  // namespace
}  // namespace aramis::gui
