// The endoscope's camera model (include/aramis/kinematics/endoscope_camera.hpp) over random tip poses, fields
// of view, baselines and aspect ratios: the optics' poses, the projection's centre and edges, the stereo
// disparity f b / Z and points behind the camera. The expectations are built from the angles and distances of
// the cases, not from the model's formulas.
#include <gtest/gtest.h>

#include <cmath>

#include "aramis/kinematics/endoscope_camera.hpp"
#include "test_support.hpp"

namespace aramis::kinematics {
namespace {

struct EndoCase {
  Transform tip;
  double fov_deg;
  double baseline_mm;
  double aspect;
};

EndoCase randomEndoCase(test::Random& rnd) {
  EndoCase c;
  c.tip = makeTransform(rnd.rotation().toRotationMatrix(),
                        Vector3(rnd.uniform(-800, 800), rnd.uniform(-800, 800), rnd.uniform(-800, 800)));
  c.fov_deg = rnd.uniform(10.0, 120.0);
  c.baseline_mm = rnd.uniform(0.5, 30.0);
  c.aspect = rnd.uniform(0.5, 2.5);
  return c;
}

// A point seen from the tip at `angle` from the view axis x_V, turned by `azimuth` from y_V towards z_V.
Vector3 endoPointAt(const Transform& tip, double distance, double angle, double azimuth) {
  const Vector3 local(std::cos(angle), std::sin(angle) * std::cos(azimuth), std::sin(angle) * std::sin(azimuth));
  return tip * (distance * local);
}

constexpr int kEndoCases = 2000;
constexpr double kEndoTol = 1e-9;

TEST(EndoscopeCamera, OpticsLieBaselineApartAlongZWithParallelAxes) {
  test::Random rnd(71);
  for (int i = 0; i < kEndoCases; ++i) {
    const EndoCase c = randomEndoCase(rnd);
    const EndoscopeCamera cam(c.tip, c.fov_deg, c.baseline_mm);
    const Transform l = cam.eyePose(Eye::Left), r = cam.eyePose(Eye::Right), m = cam.eyePose(Eye::Centre);
    EXPECT_NEAR((r.translation() - l.translation()).norm(), c.baseline_mm, 1e-9) << "case " << i;
    EXPECT_NEAR((m.translation() - c.tip.translation()).norm(), 0.0, 1e-9) << "case " << i;
    const Vector3 z = c.tip.linear().col(2);
    EXPECT_NEAR((r.translation() - c.tip.translation()).dot(z), 0.5 * c.baseline_mm, 1e-9) << "case " << i;
    EXPECT_NEAR(rotationAngle(l.linear(), c.tip.linear()), 0.0, 1e-9) << "case " << i;
    EXPECT_NEAR(rotationAngle(r.linear(), c.tip.linear()), 0.0, 1e-9) << "case " << i;
    const Matrix3 gl = cam.glRotation();
    EXPECT_NEAR(gl.determinant(), 1.0, 1e-9) << "case " << i;
    EXPECT_NEAR((-gl.col(2) - c.tip.linear().col(0)).norm(), 0.0, 1e-9) << "case " << i;
  }
}

TEST(EndoscopeCamera, PointsOnTheViewAxisProjectToTheCentreOfEveryEye) {
  test::Random rnd(72);
  for (int i = 0; i < kEndoCases; ++i) {
    const EndoCase c = randomEndoCase(rnd);
    const EndoscopeCamera cam(c.tip, c.fov_deg, c.baseline_mm);
    const double d = rnd.uniform(1.0, 500.0);
    const ImagePoint p = cam.project(endoPointAt(c.tip, d, 0.0, 0.0), c.aspect);
    ASSERT_TRUE(p.visible()) << "case " << i;
    EXPECT_NEAR(p.u, 0.0, kEndoTol) << "case " << i;
    EXPECT_NEAR(p.v, 0.0, kEndoTol) << "case " << i;
    EXPECT_NEAR(p.depth_mm, d, 1e-9) << "case " << i;
    // On an optic's own axis for the left and right eyes.
    const Vector3 on_left = cam.eyePose(Eye::Left) * Vector3(d, 0, 0);
    const ImagePoint pl = cam.project(on_left, c.aspect, Eye::Left);
    EXPECT_NEAR(pl.u, 0.0, kEndoTol) << "case " << i;
    EXPECT_NEAR(pl.v, 0.0, kEndoTol) << "case " << i;
  }
}

TEST(EndoscopeCamera, TheConeEdgeProjectsToTheImageEdges) {
  test::Random rnd(73);
  for (int i = 0; i < kEndoCases; ++i) {
    const EndoCase c = randomEndoCase(rnd);
    const EndoscopeCamera cam(c.tip, c.fov_deg, c.baseline_mm);
    const double half = deg2rad(0.5 * c.fov_deg);
    const double d = rnd.uniform(1.0, 500.0);
    // Straight up (y_V) and down at half the field of view: the top and bottom edges, horizontally centred.
    const ImagePoint top = cam.project(endoPointAt(c.tip, d, half, 0.0), c.aspect);
    const ImagePoint bottom = cam.project(endoPointAt(c.tip, d, half, kPi), c.aspect);
    EXPECT_NEAR(top.v, 1.0, 1e-9) << "case " << i;
    EXPECT_NEAR(top.u, 0.0, 1e-9) << "case " << i;
    EXPECT_NEAR(bottom.v, -1.0, 1e-9) << "case " << i;
    // Towards z_V at the horizontal half angle of the image: its right edge.
    const double half_h = std::atan(c.aspect * std::tan(half));
    const ImagePoint right = cam.project(endoPointAt(c.tip, d, half_h, 0.5 * kPi), c.aspect);
    EXPECT_NEAR(right.u, 1.0, 1e-9) << "case " << i;
    EXPECT_NEAR(right.v, 0.0, 1e-9) << "case " << i;
    // A little outside the cone upwards is outside the image, a little inside is in it.
    EXPECT_FALSE(cam.project(endoPointAt(c.tip, d, half + 1e-4, 0.0), c.aspect).visible()) << "case " << i;
    EXPECT_TRUE(cam.project(endoPointAt(c.tip, d, half - 1e-4, 0.0), c.aspect).visible()) << "case " << i;
    // In pixels: the top edge is row 0, the right edge column `width`.
    const double h_px = 480.0, w_px = c.aspect * h_px;
    EXPECT_NEAR(toPixel(top, w_px, h_px).y, 0.0, 1e-6) << "case " << i;
    EXPECT_NEAR(toPixel(right, w_px, h_px).x, w_px, 1e-6) << "case " << i;
  }
}

TEST(EndoscopeCamera, StereoDisparityIsFocalLengthTimesBaselineOverDepth) {
  test::Random rnd(74);
  for (int i = 0; i < kEndoCases; ++i) {
    const EndoCase c = randomEndoCase(rnd);
    const EndoscopeCamera cam(c.tip, c.fov_deg, c.baseline_mm);
    const double depth = rnd.uniform(20.0, 400.0);
    // Anywhere in the plane at that depth in front of the tip (lateral offsets along y_V and z_V).
    const Vector3 point = c.tip * Vector3(depth, rnd.uniform(-50, 50), rnd.uniform(-50, 50));
    const double h_px = 720.0, w_px = c.aspect * h_px;
    const double f_px = 0.5 * h_px / std::tan(deg2rad(0.5 * c.fov_deg));  // from the vertical field of view
    const PixelPoint l = toPixel(cam.project(point, c.aspect, Eye::Left), w_px, h_px);
    const PixelPoint r = toPixel(cam.project(point, c.aspect, Eye::Right), w_px, h_px);
    EXPECT_NEAR(l.x - r.x, f_px * c.baseline_mm / depth, 1e-6) << "case " << i;
    EXPECT_NEAR(l.y, r.y, 1e-6) << "case " << i;  // parallel optics: no vertical disparity
    EXPECT_NEAR(cam.focalLengthPx(h_px), f_px, 1e-9) << "case " << i;
  }
}

TEST(EndoscopeCamera, PointsBehindTheCameraAreNotVisible) {
  test::Random rnd(75);
  for (int i = 0; i < kEndoCases; ++i) {
    const EndoCase c = randomEndoCase(rnd);
    const EndoscopeCamera cam(c.tip, c.fov_deg, c.baseline_mm);
    // Behind the tip, also exactly on the axis behind it (which projects through the centre mathematically).
    const double d = rnd.uniform(1.0, 500.0);
    const ImagePoint back = cam.project(endoPointAt(c.tip, -d, 0.0, 0.0), c.aspect);
    EXPECT_FALSE(back.in_front) << "case " << i;
    EXPECT_FALSE(back.visible()) << "case " << i;
    EXPECT_LT(back.depth_mm, 0.0) << "case " << i;
    const ImagePoint side = cam.project(endoPointAt(c.tip, d, rnd.uniform(0.5 * kPi + 0.01, kPi), 1.0), c.aspect);
    EXPECT_FALSE(side.visible()) << "case " << i;
  }
}

TEST(EndoscopeCamera, RefusesAFieldOfViewOrBaselineOutOfRange) {
  EXPECT_THROW(EndoscopeCamera(Transform::Identity(), 0.0), std::invalid_argument);
  EXPECT_THROW(EndoscopeCamera(Transform::Identity(), 180.0), std::invalid_argument);
  EXPECT_THROW(EndoscopeCamera(Transform::Identity(), 70.0, -1.0), std::invalid_argument);
  EXPECT_NO_THROW(EndoscopeCamera(Transform::Identity(), 70.0, 0.0));
}

}  // namespace
}  // namespace aramis::kinematics
