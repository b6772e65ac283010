#pragma once
// The endoscope's camera as geometry (no Qt, no Coin): its optics' poses and the pinhole projection of a
// basis-frame point into its image (docs/gui.md "The endoscope view").
//
// Conventions (the GUI's SoPerspectiveCamera is set up from exactly these):
// * The camera sits at the tip frame V of the camera track (ArmKinematics::tipPose): it looks along x_V; the
//   image's right is z_V and its up is y_V (so that right x up = -view, the OpenGL camera convention).
// * A stereo endoscope has two optics `baseline` apart along z_V: the left one at -baseline/2 z_V, the right
//   one at +baseline/2 z_V, both with the tip frame's axes (parallel optical axes, no toe-in).
// * The field of view is the full VERTICAL angle of the image (Coin's heightAngle): a point at half that angle
//   from the view axis, straight up or down, lies on the image's top or bottom edge. The horizontal half angle
//   is atan(aspect tan(fov / 2)), aspect = width / height.
// * Normalised image coordinates: u to the right, v up, both -1 .. 1 over the image, (0, 0) at its centre.
#include "aramis/kinematics/frame.hpp"

namespace aramis::kinematics {

enum class Eye { Centre, Left, Right };

struct ImagePoint {
  double u = 0.0, v = 0.0;  // normalised image coordinates (meaningless when !in_front)
  double depth_mm = 0.0;    // distance along the view axis from the optic (negative: behind it)
  bool in_front = false;    // depth > 0
  // In front and inside the image's rectangle (edges included).
  bool visible() const;
};

class EndoscopeCamera {
 public:
  // basis_T_tip: the camera track's tip pose (basis frame, mm); field of view (deg, (0, 180)); baseline (mm, 0
  // for a mono camera). Throws std::invalid_argument outside those ranges.
  EndoscopeCamera(const Transform& basis_T_tip, double field_of_view_deg, double baseline_mm = 0.0);

  // basis_T_eye: origin at the optic, axes of the tip frame (x_V view axis).
  Transform eyePose(Eye eye) const;
  // basis_R_gl: the eye's rotation in the OpenGL camera convention (x right, y up, z against the view).
  Matrix3 glRotation() const;
  ImagePoint project(const Vector3& basis_point_mm, double aspect, Eye eye = Eye::Centre) const;

  // Focal length in pixels of an image `height_px` high: (height / 2) / tan(fov / 2).
  double focalLengthPx(double height_px) const;
  double halfFieldOfViewRad() const { return half_fov_rad_; }
  double baselineMm() const { return baseline_mm_; }
  const Transform& tipPose() const { return basis_T_tip_; }

 private:
  Transform basis_T_tip_;
  double half_fov_rad_;
  double baseline_mm_;
};

// Pixel position (x right, y down, origin at the top-left corner of the top-left pixel) of a normalised
// image point in an image of width x height pixels.
struct PixelPoint {
  double x = 0.0, y = 0.0;
};
PixelPoint toPixel(const ImagePoint& p, double width_px, double height_px);

}  // namespace aramis::kinematics
