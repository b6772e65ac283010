#pragma once
// Oriented and axis-aligned bounding boxes (thesis 3.2, fig. 3.6) and their exact tests.
//
// An Obb is a closed box: centre c, orthonormal axes u_0, u_1, u_2 (the columns of `axes`) and half
// extents h_i >= 0, i.e. the points c + sum_i s_i h_i u_i with |s_i| <= 1. Zero half extents are allowed:
// a flat box (plate), a needle (segment) or a point. Units: mm.
//
// intersects() is the complete separating-axis test (SAT) of Gottschalk/Eberly: two convex polytopes are
// disjoint exactly when their projections onto some axis are disjoint, and for two boxes it suffices to try
// the 3 + 3 face normals and the 9 cross products u_i x v_j of edge directions. This is exact where the
// corner-and-edge test of the thesis is not (docs/collision.md shows the needle-through-plate case it misses).
#include <array>
#include <cmath>
#include <limits>

#include "aramis/kinematics/frame.hpp"

namespace aramis::collision {

using kinematics::Matrix3;
using kinematics::Transform;
using kinematics::Vector3;

// Default slack of the closed-box test: boxes whose gap along a separating axis is at most this count as
// touching (1 nm: far below any mechanical meaning, about six orders of magnitude above the rounding of
// double coordinates at set-up scale, ~1e-12 mm).
inline constexpr double kTouchToleranceMm = 1e-6;

struct Obb {
  Vector3 center = Vector3::Zero();
  Matrix3 axes = Matrix3::Identity();  // columns: the box axes in the frame of `center` (orthonormal)
  Vector3 half = Vector3::Zero();      // half extents along the columns of `axes`, >= 0

  // The box with its centre and axes given by a pose (basis_T_box) and half extents.
  static Obb fromPose(const Transform& frame_T_box, const Vector3& half_mm);
  // The same box seen from another frame: other_T_frame * box.
  Obb transformed(const Transform& other_T_frame) const;
  // Corner k has coordinate +h_i along u_i where bit i of k is set, else -h_i.
  std::array<Vector3, 8> corners() const;
  // True for a point inside or on the closed box (with slack tolerance_mm along each axis).
  bool contains(const Vector3& p, double tolerance_mm = 0.0) const;
};

// Exact test of two closed boxes. Semantics of tolerance_mm (docs/collision.md):
//  * true when no one of the 15 axes separates the projections by more than tolerance_mm; every pair whose
//    Euclidean distance is at most tolerance_mm (touching boxes included) is reported as intersecting;
//  * false means an axis separates the boxes by more than tolerance_mm, so they are at least that far apart.
//  A negative tolerance asks for overlap deeper than |tolerance_mm| along every axis.
//  Rounding: each comparison carries a slack of 64 ulp of the pair's scale (|c_a - c_b| + sum of halves),
//  so exactly touching boxes stay touching at tolerance 0. Cross-product axes of (nearly) parallel edges
//  have length |u_i x v_j| ~ sin(angle); below the rounding slack such an axis cannot separate, which is
//  correct for exactly parallel edges (the face axes then complete the test) and conservative by at most
//  ~1e-7 of the box size for edges within ~1e-7 rad of parallel. No allocation; about 30 ns.
bool intersects(const Obb& a, const Obb& b, double tolerance_mm = kTouchToleranceMm);

// The largest gap between the projections of the boxes over the 15 SAT axes (mm). Positive: the boxes are
// disjoint and at least this far apart (a lower bound of the Euclidean distance; equal to it when the
// closest features are a face and anything, or two non-parallel edges). Zero or negative: they intersect
// and -gap is the smallest overlap of the projections (an upper bound of the penetration depth).
double separatingGap(const Obb& a, const Obb& b);

// Exact Euclidean distance between two closed boxes (0 when they intersect), from the closest features:
// the 16 corner-box distances and the 144 edge-edge segment distances (when two disjoint polytopes are
// closest, some closest pair involves a vertex or two edges). About 1-2 us; use separatingGap() or
// Aabb::distance() as cheap lower bounds first.
double separation(const Obb& a, const Obb& b);

// Axis-aligned box in the frame of the OBBs it was built from (broad phase of thesis 3.2: the extreme
// corner coordinates of a set of OBBs). An empty Aabb has min > max and overlaps nothing.
struct Aabb {
  Vector3 min = Vector3::Constant(std::numeric_limits<double>::infinity());
  Vector3 max = Vector3::Constant(-std::numeric_limits<double>::infinity());

  static Aabb of(const Obb& box);
  bool empty() const { return (min.array() > max.array()).any(); }
  void extend(const Obb& box) { extend(of(box)); }
  void extend(const Aabb& other) {
    min = min.cwiseMin(other.min);
    max = max.cwiseMax(other.max);
  }
  // Closed overlap test with the same slack as intersects(): gaps up to tolerance_mm count as touching.
  // Inline, scalar, with early exit: the broad phase calls it for every candidate pair.
  bool overlaps(const Aabb& other, double tolerance_mm = kTouchToleranceMm) const {
    return min.x() <= other.max.x() + tolerance_mm && other.min.x() <= max.x() + tolerance_mm &&
           min.y() <= other.max.y() + tolerance_mm && other.min.y() <= max.y() + tolerance_mm &&
           min.z() <= other.max.z() + tolerance_mm && other.min.z() <= max.z() + tolerance_mm;
  }
  // Euclidean distance between the two boxes (0 when they overlap); a lower bound for their contents.
  double distance(const Aabb& other) const;
};

// Half extent of a box along frame axis k is sum_i h_i |u_i,k| (written out: Eigen's abs-product is not
// unrolled, and the broad phase needs this for every box of every query).
inline Aabb Aabb::of(const Obb& box) {
  const Matrix3& u = box.axes;
  const Vector3& h = box.half;
  const Vector3 reach(std::abs(u(0, 0)) * h[0] + std::abs(u(0, 1)) * h[1] + std::abs(u(0, 2)) * h[2],
                      std::abs(u(1, 0)) * h[0] + std::abs(u(1, 1)) * h[1] + std::abs(u(1, 2)) * h[2],
                      std::abs(u(2, 0)) * h[0] + std::abs(u(2, 1)) * h[1] + std::abs(u(2, 2)) * h[2]);
  return {box.center - reach, box.center + reach};
}

}  // namespace aramis::collision
