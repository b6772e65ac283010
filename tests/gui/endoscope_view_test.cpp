// The endoscope's view (src/gui/endoscope_view.hpp) in a real main window over the offline default set-up
// (the robots at their home postures): the instruments appear where the headless camera model
// (kinematics::EndoscopeCamera) puts their tips, the stereo pair's shift of a marker at a known depth is f b / Z, the
// overlay's alignment cue and E-STOP banner, modes and the set-up without a camera. Screenshots
// gui_endoscope_*.png stay in the build folder.
#include <gtest/gtest.h>

#include <Inventor/Qt/SoQt.h>
#include <Inventor/actions/SoSearchAction.h>
#include <Inventor/nodes/SoLightModel.h>
#include <Inventor/nodes/SoMaterial.h>
#include <Inventor/nodes/SoSelection.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoSphere.h>
#include <Inventor/nodes/SoTranslation.h>
#include <cmath>
#include <filesystem>

#include <QAction>
#include <QApplication>
#include <QColor>
#include <QImage>
#include <QLabel>
#include <QScreen>
#include <QTest>
#include <QWindow>

#include "aramis/model/setup.hpp"
#include "aramis/view/coin_conversions.hpp"
#include "aramis/view/so_setup_view.hpp"
#include "command_line.hpp"
#include "endoscope_view.hpp"
#include "main_window.hpp"
#include "overlay_painter.hpp"
#include "room_setup_model.hpp"

namespace aramis::gui {
namespace {

const std::filesystem::path kEndoArtifacts = ARAMIS_GUI_ARTIFACTS;

std::unique_ptr<MainWindow> offlineEndoWindow(const model::SetUp& setup) {
  auto w = std::make_unique<MainWindow>(std::make_unique<OfflineSetUpModel>(setup, loadConsole()));
  w->show();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(w.get()));
  return w;
}

EndoscopeView& openEndo(MainWindow& w) {
  EndoscopeView* endo = w.openEndoscopeView();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(endo));
  QApplication::processEvents();
  return *endo;
}

void keepEndoPicture(const QImage& picture, const std::string& name) {
  std::filesystem::create_directories(kEndoArtifacts);
  EXPECT_TRUE(picture.save(QString::fromStdString((kEndoArtifacts / (name + ".png")).string()), "PNG"));
}

// Pixels of a (2r+1)^2 window whose largest channel differs by more than 4 between the pictures.
int changedPixels(const QImage& a, const QImage& b, int cx, int cy, int r) {
  int n = 0;
  for (int y = std::max(0, cy - r); y <= std::min(a.height() - 1, cy + r); ++y)
    for (int x = std::max(0, cx - r); x <= std::min(a.width() - 1, cx + r); ++x) {
      const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
      const int d =
          std::max({std::abs(qRed(p) - qRed(q)), std::abs(qGreen(p) - qGreen(q)), std::abs(qBlue(p) - qBlue(q))});
      if (d > 4) ++n;
    }
  return n;
}

// Removes a node from its parent under `root` and puts it back when destroyed: the picture without it.
class HiddenNode {
 public:
  HiddenNode(SoNode* root, SoNode* node) : node_(node) {
    SoSearchAction search;
    search.setNode(node);
    search.apply(root);
    if (search.getPath() == nullptr) return;
    parent_ = static_cast<SoGroup*>(search.getPath()->getNodeFromTail(1));
    index_ = parent_->findChild(node);
    node_->ref();
    parent_->removeChild(index_);
  }
  ~HiddenNode() {
    if (parent_ == nullptr) return;
    parent_->insertChild(node_, index_);
    node_->unref();
  }
  HiddenNode(const HiddenNode&) = delete;
  HiddenNode& operator=(const HiddenNode&) = delete;
  bool hidden() const { return parent_ != nullptr; }

 private:
  SoNode* node_;
  SoGroup* parent_ = nullptr;
  int index_ = -1;
};

TEST(EndoscopeView, ShowsBothInstrumentsWhereTheCameraModelPutsTheirTips) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  auto w = offlineEndoWindow(setup);
  EndoscopeView& endo = openEndo(*w);
  ASSERT_TRUE(endo.hasCamera());
  EXPECT_EQ(endo.cameraTrack(), 4);
  const QImage with = endo.grabFrame();
  ASSERT_FALSE(with.isNull());
  keepEndoPicture(with, "gui_endoscope_mono");
  ASSERT_TRUE(endo.camera().has_value());
  // The camera where the model puts it: the camera track's tip pose from its own kinematics.
  const kinematics::Transform expected_tip =
      setup.track(4).kinematics().tipPose(kinematics::ArmJoints{w->trackJoints(4), {}});
  EXPECT_LT((endo.camera()->tipPose().translation() - expected_tip.translation()).norm(), 1e-9);
  const double aspect = static_cast<double>(with.width()) / with.height();
  for (const int track : {1, 2}) {
    const kinematics::Transform tip =
        setup.track(track).kinematics().tipPose(kinematics::ArmJoints{w->trackJoints(track), {}});
    const kinematics::ImagePoint at = endo.camera()->project(tip.translation(), aspect);
    ASSERT_TRUE(at.visible()) << "track " << track << ": its tip is outside the endoscope's field (u " << at.u << ", v "
                              << at.v << ", depth " << at.depth_mm << " mm)";
    const kinematics::PixelPoint px = kinematics::toPixel(at, with.width(), with.height());
    QImage without;
    {
      const HiddenNode hide(w->sceneRoot(), w->setupView().instrument(track).root());
      ASSERT_TRUE(hide.hidden());
      without = endo.grabFrame();
    }
    keepEndoPicture(without, "gui_endoscope_without_" + std::to_string(track));
    const int x = static_cast<int>(px.x), y = static_cast<int>(px.y);
    // Around the tip the instrument's jaws cover what lies behind them: a good part of the pixels within 6 px
    // change when it is hidden. At the other instrument's tip nothing changes.
    const int changed = changedPixels(with, without, x, y, 6);
    EXPECT_GE(changed, 13 * 13 / 5) << "track " << track << ": no instrument drawn at its tip, pixel (" << x << ", "
                                    << y << ")";
    const int other = track == 1 ? 2 : 1;
    const kinematics::Transform other_tip =
        setup.track(other).kinematics().tipPose(kinematics::ArmJoints{w->trackJoints(other), {}});
    const kinematics::PixelPoint opx =
        kinematics::toPixel(endo.camera()->project(other_tip.translation(), aspect), with.width(), with.height());
    EXPECT_EQ(changedPixels(with, without, static_cast<int>(opx.x), static_cast<int>(opx.y), 6), 0)
        << "hiding instrument " << track << " changed the picture at instrument " << other << "'s tip";
  }
}

// A small uniformly coloured sphere (no lighting: one colour) under the main window's overlay group.
SoSeparator* makeMarker(const kinematics::Vector3& at_mm, double radius_mm) {
  auto* marker = new SoSeparator;
  auto* model = new SoLightModel;
  model->model = SoLightModel::BASE_COLOR;
  auto* material = new SoMaterial;
  material->diffuseColor = SbColor(1.0f, 0.0f, 1.0f);
  auto* place = new SoTranslation;
  place->translation = view::toSbVec3f(at_mm);
  auto* sphere = new SoSphere;
  sphere->radius = static_cast<float>(radius_mm);
  marker->addChild(model);
  marker->addChild(material);
  marker->addChild(place);
  marker->addChild(sphere);
  return marker;
}

bool isMarker(QRgb rgb) { return qRed(rgb) > 200 && qBlue(rgb) > 200 && qGreen(rgb) < 60; }

struct Centroid {
  double x = 0.0, y = 0.0;
  int pixels = 0;
};

// The marker's pixels in columns [x0, x1) of the picture, x relative to x0 (pixel centres).
Centroid markerCentroid(const QImage& picture, int x0, int x1) {
  Centroid c;
  for (int y = 0; y < picture.height(); ++y)
    for (int x = x0; x < x1; ++x)
      if (isMarker(picture.pixel(x, y))) {
        c.x += x - x0 + 0.5;
        c.y += y + 0.5;
        ++c.pixels;
      }
  if (c.pixels > 0) {
    c.x /= c.pixels;
    c.y /= c.pixels;
  }
  return c;
}

TEST(EndoscopeView, StereoPairShiftsAMarkerAtKnownDepthByFocalLengthTimesBaselineOverDepth) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  auto w = offlineEndoWindow(setup);
  EndoscopeView& endo = openEndo(*w);
  ASSERT_TRUE(endo.setMode(EndoscopeMode::SideBySide));
  const double baseline = setup.track(4).instrument.stereo_baseline_mm.value();
  const double fov_deg = setup.track(4).instrument.field_of_view_deg.value();
  EXPECT_DOUBLE_EQ(endo.baselineMm(), baseline);
  // The marker on the endoscope's view axis, Z mm in front of its optics (in the plane of both optics).
  const kinematics::Transform tip = setup.track(4).kinematics().tipPose(kinematics::ArmJoints{w->trackJoints(4), {}});
  constexpr double kDepthMm = 40.0;
  SoSeparator* marker = makeMarker(tip * kinematics::Vector3(kDepthMm, 0.0, 0.0), 2.0);
  w->overlayRoot()->addChild(marker);
  for (const double b : {baseline, 0.001}) {
    endo.setBaselineMm(b);
    const QImage pair = endo.grabFrame();
    ASSERT_FALSE(pair.isNull());
    if (b == baseline) keepEndoPicture(pair, "gui_endoscope_side_by_side");
    const int eye_w = pair.width() / 2;
    EXPECT_EQ(endo.eyeSize(), QSize(eye_w, pair.height()));
    const Centroid left = markerCentroid(pair, 0, eye_w), right = markerCentroid(pair, eye_w, 2 * eye_w);
    ASSERT_GT(left.pixels, 20) << "baseline " << b << ": the marker is not in the left image";
    ASSERT_GT(right.pixels, 20) << "baseline " << b << ": the marker is not in the right image";
    // f in pixels from the vertical field of view and the eye's height; the left optic sits on the image's
    // left, so the marker lies right of centre in the left image and left of it in the right one.
    const double f_px = 0.5 * pair.height() / std::tan(kinematics::deg2rad(0.5 * fov_deg));
    const double expected = f_px * b / kDepthMm;
    constexpr double kTolerancePx = 1.0;
    EXPECT_NEAR(left.x - right.x, expected, kTolerancePx) << "baseline " << b;
    EXPECT_NEAR(left.x - 0.5 * eye_w, 0.5 * expected, kTolerancePx) << "baseline " << b;
    EXPECT_NEAR(left.y, right.y, 0.5) << "parallel optics: no vertical shift";
    EXPECT_NEAR(left.y, 0.5 * pair.height(), kTolerancePx) << "the marker lies on the view axis";
  }
  w->overlayRoot()->removeChild(marker);
}

QRgb pixelAt(const QImage& picture, const QPoint& at) { return picture.pixel(at); }
bool isGreen(QRgb c) { return qGreen(c) > 150 && qRed(c) < 100 && qBlue(c) < 100; }
bool isRed(QRgb c) { return qRed(c) > 150 && qGreen(c) < 60 && qBlue(c) < 60; }

ConsoleOverlay consoleOverlay(double error_left_deg, double error_right_deg, bool estop) {
  ConsoleOverlay o;
  const double threshold = kinematics::deg2rad(10.0);
  o.masters.push_back({"phantom-right", 1, "aligning", kinematics::deg2rad(error_left_deg), threshold, 0.4});
  o.masters.push_back({"phantom-left", 2, "aligning", kinematics::deg2rad(error_right_deg), threshold, 1.2});
  o.instrument_force_n = {{1, 0.8}, {2, 2.4}};
  o.estop = estop;
  o.skill_run = "knot: step 2 of 5";
  return o;
}

TEST(EndoscopeView, TheAlignmentCueIsGreenExactlyBelowTheThresholdAndTheBannerShowsOnEmergencyStop) {
  auto w = offlineEndoWindow(aramis::model::SetUp::loadNamed("default"));
  EndoscopeView& endo = openEndo(*w);
  const QImage plain = endo.grabFrame();
  for (const EndoscopeMode mode : {EndoscopeMode::Mono, EndoscopeMode::SideBySide}) {
    ASSERT_TRUE(endo.setMode(mode));
    const QSize eye = endo.eyeSize();
    const std::vector<int> eyes_x =
        mode == EndoscopeMode::Mono ? std::vector<int>{0} : std::vector<int>{0, eye.width()};
    // Errors below, at and above the 10 deg threshold, without and with the emergency stop.
    for (const auto& [error_deg, estop] :
         std::vector<std::pair<double, bool>>{{3.0, false}, {10.0, true}, {25.0, false}}) {
      const ConsoleOverlay o = consoleOverlay(error_deg, 30.0, estop);
      endo.setOverlay(o);
      EXPECT_EQ(endo.estopBannerShown(), estop);
      const QImage picture = endo.grabFrame();
      keepEndoPicture(picture, std::string("gui_endoscope_overlay_") + toString(mode) + "_" +
                                   std::to_string(static_cast<int>(error_deg)));
      const OverlayLayout layout = layoutOverlay(o, eye);
      ASSERT_EQ(layout.cues.size(), 2u);
      for (const int x0 : eyes_x) {  // the overlay in each eye
        const QPoint shift(x0, 0);
        const QRgb cue = pixelAt(picture, layout.cues[0].center() + shift);
        EXPECT_EQ(isGreen(cue), error_deg < 10.0)
            << toString(mode) << " error " << error_deg << " deg: cue " << QColor(cue).name().toStdString();
        if (error_deg >= 10.0) {
          EXPECT_GT(qRed(cue), 200) << "amber or red above the threshold";
        }
        EXPECT_TRUE(isRed(pixelAt(picture, layout.cues[1].center() + shift))) << "30 deg: red";
        // The banner: red across the top of the eye (its left end, clear of the text) only when stopped.
        const QPoint banner_probe = QPoint(4, std::max(4, eye.height() / 20)) + shift;
        EXPECT_EQ(isRed(pixelAt(picture, banner_probe)), estop) << toString(mode) << " error " << error_deg;
        if (!estop && mode == EndoscopeMode::Mono) {
          EXPECT_EQ(picture.pixel(banner_probe), plain.pixel(banner_probe)) << "no banner: the scene shows";
        }
      }
    }
    endo.setOverlay({});
  }
}

TEST(EndoscopeView, ASetUpWithoutACameraInstrumentSaysSoInsteadOfRendering) {
  aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  for (model::Track& t : setup.tracks) t.instrument.field_of_view_deg.reset();
  auto w = offlineEndoWindow(setup);
  EndoscopeView* endo = w->openEndoscopeView();
  ASSERT_NE(endo, nullptr);
  EXPECT_FALSE(endo->hasCamera());
  EXPECT_EQ(endo->cameraTrack(), 0);
  EXPECT_TRUE(endo->grabFrame().isNull());
  EXPECT_FALSE(endo->setMode(EndoscopeMode::SideBySide));
  auto* label = endo->findChild<QLabel*>("no_camera");
  ASSERT_NE(label, nullptr);
  EXPECT_TRUE(label->isVisible());
  EXPECT_TRUE(label->text().contains("no camera instrument")) << label->text().toStdString();
}

TEST(EndoscopeView, ModesTheContextCannotDoAreRefusedAndTheViewGoesFullScreen) {
  auto w = offlineEndoWindow(aramis::model::SetUp::loadNamed("default"));
  EndoscopeView& endo = openEndo(*w);
  EXPECT_EQ(w->endoscopeView(), &endo);
  for (const EndoscopeMode m : {EndoscopeMode::Anaglyph, EndoscopeMode::QuadBuffer, EndoscopeMode::InterleavedRows,
                                EndoscopeMode::InterleavedColumns, EndoscopeMode::Mono}) {
    const EndoscopeMode before = endo.mode();
    const bool ok = endo.setMode(m);
    EXPECT_EQ(endo.mode(), ok ? m : before) << toString(m);
    if (ok) {
      const QImage picture = endo.grabFrame();
      EXPECT_FALSE(picture.isNull()) << toString(m);
      keepEndoPicture(picture, std::string("gui_endoscope_") + toString(m));
    }
  }
  EXPECT_TRUE(endo.setMode(EndoscopeMode::Anaglyph)) << "anaglyph needs nothing of the context";
  // A mono endoscope has no stereo.
  endo.setBaselineMm(0.0);
  EXPECT_FALSE(endo.setMode(EndoscopeMode::SideBySide));
  QScreen* screen = EndoscopeView::preferredScreen();
  ASSERT_NE(screen, nullptr);
  endo.showFullScreenOn(screen);
  QApplication::processEvents();
  EXPECT_TRUE(endo.isFullScreen());
  EXPECT_TRUE(endo.fullScreenAction()->isChecked());
  EXPECT_EQ(endo.windowHandle()->screen(), screen);
  endo.fullScreenAction()->setChecked(false);
  QApplication::processEvents();
  EXPECT_FALSE(endo.isFullScreen());
}

TEST(EndoscopeCommandLine, ViewAndBenchFramesAreParsedAndBadValuesRefused) {
  EXPECT_EQ(parseCommandLine({}).view, ViewChoice::Overview);
  EXPECT_EQ(parseCommandLine({"--view", "endoscope"}).view, ViewChoice::Endoscope);
  EXPECT_EQ(parseCommandLine({"--view=endoscope-stereo"}).view, ViewChoice::EndoscopeStereo);
  EXPECT_EQ(parseCommandLine({"--view", "overview", "--screenshot", "a.png"}).view, ViewChoice::Overview);
  const GuiOptions bench = parseCommandLine({"--view", "endoscope", "--bench-frames", "300"});
  ASSERT_TRUE(bench.bench_frames.has_value());
  EXPECT_EQ(*bench.bench_frames, 300);
  EXPECT_TRUE(bench.quitTime().has_value()) << "a benchmark quits by itself";
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--view"},
                                              {"--view", "endo"},
                                              {"--view", ""},
                                              {"--view", "Endoscope"},
                                              {"--view", "endoscope", "--bench-frames", "0"},
                                              {"--view", "endoscope", "--bench-frames", "-5"},
                                              {"--view", "endoscope", "--bench-frames", "1.5"},
                                              {"--view", "endoscope", "--bench-frames", "x"},
                                              {"--bench-frames", "100"}})
    EXPECT_THROW(parseCommandLine(bad), UsageError) << bad.back();
  for (const ViewChoice v : {ViewChoice::Overview, ViewChoice::Endoscope, ViewChoice::EndoscopeStereo})
    EXPECT_EQ(parseViewChoice(toString(v)), v);
  EXPECT_NE(usage("aramis").find("--view"), std::string::npos);
}

}  // namespace
}  // namespace aramis::gui

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (::testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();  // test discovery needs no display
  SoQt::init(argc, argv, "aramis_gui_endoscope_tests", "AramisTest");
  const int rc = RUN_ALL_TESTS();
  SoQt::done();
  return rc;
}
