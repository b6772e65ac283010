#pragma once
// Test-only references for the OBB tests and benchmarks: FCL's box-box collide and distance on the same boxes,
// the thesis' corner-and-edge test (kept as the documented example of what not to do), and a generator of
// random box pairs with the degenerate families (flat, needle, point, nested, identical, crossed
// bars, needle through plate in both orders, parallel and nearly parallel edges, near touching).
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "aramis/collision/obb.hpp"
#include "test_support.hpp"

namespace aramis::test {

using collision::Obb;
using kinematics::Matrix3;
using kinematics::Vector3;

inline fcl::Transform3d fclPose(const Obb& box) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = box.axes;
  t.translation() = box.center;
  return t;
}

// FCL's box-box narrow phase (GJKSolver_libccd -> boxBoxIntersect, the ODE SAT) on reused shapes.
class FclBoxPair {
 public:
  bool collide(const Obb& a, const Obb& b) {
    set(a, b);
    fcl::CollisionResultd result;
    return fcl::collide(&box_a_, fclPose(a), &box_b_, fclPose(b), request_, result) > 0;
  }
  // FCL's distance (GJK); negative or zero when they collide.
  double distance(const Obb& a, const Obb& b) {
    set(a, b);
    fcl::DistanceRequestd request;
    request.enable_nearest_points = false;
    fcl::DistanceResultd result;
    return fcl::distance(&box_a_, fclPose(a), &box_b_, fclPose(b), request, result);
  }

 private:
  void set(const Obb& a, const Obb& b) {
    box_a_.side = 2.0 * a.half;
    box_b_.side = 2.0 * b.half;
  }
  fcl::Boxd box_a_{1.0, 1.0, 1.0}, box_b_{1.0, 1.0, 1.0};
  fcl::CollisionRequestd request_;
};

// Thesis 3.2, the corner-and-edge test as described (fig. 3.8), kept as a reference of what NOT to do:
// (1) a corner of B inside A, (2) an edge of B crossing a face of A (both in A's frame, where A is an AABB),
// (3) a corner of A inside B. It misses intersections in which only edges of A cross faces of B, e.g. a
// needle A through a plate B: no corner of either box lies inside the other, and the plate's edges are far
// from the needle. The SAT of obb.hpp has no such blind spot.
inline bool thesisCornerEdgeTest(const Obb& a, const Obb& b) {
  const Matrix3 a_R = a.axes.transpose();
  std::array<Vector3, 8> bc = b.corners();
  for (Vector3& p : bc) p = a_R * (p - a.center);  // B's corners in A's frame
  const Vector3 lo = -a.half, hi = a.half;
  for (const Vector3& p : bc)
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) return true;  // eq. 3.2
  static constexpr int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                        {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (const auto& e : kEdges) {
    const Vector3& p = bc[static_cast<std::size_t>(e[0])];
    const Vector3& q = bc[static_cast<std::size_t>(e[1])];
    for (int k = 0; k < 3; ++k) {
      for (const double plane : {lo[k], hi[k]}) {
        // The edge must straddle the face plane: min < plane < max (the thesis' condition).
        if (!(std::min(p[k], q[k]) < plane && plane < std::max(p[k], q[k]))) continue;
        const Vector3 x = p + (plane - p[k]) / (q[k] - p[k]) * (q - p);  // intersection point P
        bool on_face = true;
        for (int i = 0; i < 3; ++i)
          if (i != k && (x[i] < lo[i] || x[i] > hi[i])) on_face = false;
        if (on_face) return true;
      }
    }
  }
  const Matrix3 b_R = b.axes.transpose();
  for (const Vector3& corner : a.corners()) {
    const Vector3 p = b_R * (corner - b.center);
    if ((p.array() >= -b.half.array()).all() && (p.array() <= b.half.array()).all()) return true;
  }
  return false;
}

// Rotation by `angle` about a random axis.
inline Matrix3 smallRotation(Random& rnd, double angle) {
  return Eigen::AngleAxisd(angle, rnd.unitVector()).toRotationMatrix();
}

enum class PairKind {
  General,
  Flat,
  Needle,
  Point,
  Nested,
  Identical,
  CrossedBars,
  NeedleThroughPlate,
  PlateAroundNeedle,  // the same pair in the other order
  Parallel,
  NearParallel,
  NearTouching,
  Touching,  // built to touch (gap 0 or within the tolerance) or to miss by twice it: checked by the rule
  Count
};

inline const char* toString(PairKind k) {
  static constexpr const char* kNames[] = {"general",
                                           "flat",
                                           "needle",
                                           "point",
                                           "nested",
                                           "identical",
                                           "crossed-bars",
                                           "needle-through-plate",
                                           "plate-around-needle",
                                           "parallel",
                                           "near-parallel",
                                           "near-touching",
                                           "touching"};
  return kNames[static_cast<int>(k)];
}

struct BoxPair {
  Obb a, b;
  PairKind kind = PairKind::General;
  double gap = 0.0;              // Touching: the Euclidean distance by construction (negative: penetration)
  bool separating_axis = false;  // Touching: the contact normal is one of the 15 SAT axes
};

// A touching pair by construction: a feature of A (face, edge or corner, by the number of axes in its normal
// cone) with outward normal m, and a feature of B whose outward normal is -m, B shifted by `gap` along m.
// For gap >= 0 the Euclidean distance is exactly `gap`: A lies in m.x <= m.p, B in m.x >= m.p + gap, and p,
// p + gap m belong to A and B. `separating_axis` tells whether m is one of the 15 SAT axes (a face normal of
// either box or the cross product of an edge of each), so that gap > tolerance must be reported as disjoint.
struct TouchingPair {
  Obb a, b;
  double gap = 0.0;
  bool separating_axis = false;
};

class PairGenerator {
 public:
  explicit PairGenerator(std::uint64_t salt) : rnd_(salt) {}

  BoxPair next(PairKind kind) {
    const double s = std::pow(10.0, rnd_.uniform(-1.0, 3.0));  // 0.1 mm .. 1 m
    BoxPair p;
    p.kind = kind;
    switch (kind) {
      case PairKind::General: p.a = box(s), p.b = box(s); break;
      case PairKind::Flat:
        p.a = box(s), p.b = box(s);
        p.a.half[index()] = 0.0;
        if (coin()) p.b.half[index()] = 0.0;
        break;
      case PairKind::Needle: p.a = needle(s, coin() ? 0.0 : 1e-9 * s), p.b = coin() ? needle(s, 0.0) : box(s); break;
      case PairKind::Point:
        p.a = box(s), p.b = box(s);
        p.b.half.setZero();
        break;
      case PairKind::Nested: p = nested(s); break;
      case PairKind::Identical:
        p.a = box(s);
        p.b = p.a;
        break;
      case PairKind::CrossedBars: p = crossedBars(s); break;
      case PairKind::NeedleThroughPlate:
      case PairKind::PlateAroundNeedle:
        p = needleThroughPlate(s);
        if (kind == PairKind::PlateAroundNeedle) std::swap(p.a, p.b);
        break;
      case PairKind::Parallel:
        p.a = box(s), p.b = box(s);
        p.b.axes = permutedAxes(p.a.axes);
        break;
      case PairKind::NearParallel:
        p.a = box(s), p.b = box(s);
        p.b.axes = smallRotation(rnd_, std::pow(10.0, rnd_.uniform(-12.0, -2.0))) * permutedAxes(p.a.axes);
        break;
      case PairKind::NearTouching: {
        const double gap = (coin() ? 1.0 : -1.0) * std::pow(10.0, rnd_.uniform(-5.0, -1.0)) * s;
        const TouchingPair t = touching(s, gap);
        p.a = t.a, p.b = t.b;
        break;
      }
      case PairKind::Touching: {
        const double tol = collision::kTouchToleranceMm;
        const double gap = std::array<double, 4>{0.0, 0.5 * tol, -0.5 * tol, 2.0 * tol}[index() + (coin() ? 1 : 0)];
        const TouchingPair t = touching(s, gap);
        p.a = t.a, p.b = t.b, p.gap = t.gap, p.separating_axis = t.separating_axis;
        break;
      }
      case PairKind::Count: break;
    }
    p.kind = kind;
    return p;
  }

  TouchingPair touching(double s, double gap) {
    TouchingPair out;
    out.a = box(s);
    out.gap = gap;
    // Flat and needle boxes too, for contact (gap >= 0); a penetration needs thickness along m.
    const bool degenerate = gap >= 0.0 && coin();
    if (degenerate && coin()) out.a.half[index()] = 0.0;
    // Feature of A: the axes with a fixed sign (1 face, 2 edge, 3 corner) and m in their cone.
    const int a_axes = 1 + static_cast<int>(rnd_.uniform(0.0, 3.0)) % 3;
    const int first = index();
    Vector3 local_m = Vector3::Zero(), local_p = Vector3::Zero();
    for (int i = 0; i < 3; ++i) {
      const int axis = (first + i) % 3;
      const double sign = coin() ? 1.0 : -1.0;
      if (i < a_axes) {
        local_m[axis] = sign * rnd_.uniform(0.2, 1.0);
        local_p[axis] = sign * out.a.half[axis];
      } else {
        local_p[axis] = rnd_.uniform(-0.9, 0.9) * out.a.half[axis];
      }
    }
    local_m.normalize();
    const Vector3 m = out.a.axes * local_m;
    const Vector3 p = out.a.center + out.a.axes * local_p;
    // Feature of B facing -m: a face (b_2 = -m), an edge (b_0 perpendicular to m) or a corner (any axes).
    const int b_kind = static_cast<int>(rnd_.uniform(0.0, 3.0)) % 3;
    out.b = box(s);
    if (b_kind == 0) out.b.axes = frameWithColumn(m, 2);
    if (b_kind == 1) out.b.axes = frameWithColumn(m.cross(rnd_.unitVector()).normalized(), 0);
    if (degenerate && coin()) out.b.half[index()] = 0.0;
    // The support point of B towards -m: v = c_B - sum_i sign(b_i . m) h_i b_i, with interior values along
    // axes perpendicular to m (numerically |b_i . m| tiny).
    Vector3 offset = Vector3::Zero();
    for (int i = 0; i < 3; ++i) {
      const double d = out.b.axes.col(i).dot(m);
      const double t = std::abs(d) < 1e-9 ? rnd_.uniform(-0.9, 0.9) : (d > 0.0 ? -1.0 : 1.0);
      offset += t * out.b.half[i] * out.b.axes.col(i);
    }
    out.b.center = p + gap * m - offset;
    out.separating_axis = a_axes == 1 || b_kind == 0 || (a_axes == 2 && b_kind == 1);
    return out;
  }

  Random& random() { return rnd_; }

 private:
  bool coin() { return rnd_.uniform(0.0, 1.0) < 0.5; }
  int index() { return static_cast<int>(rnd_.uniform(0.0, 3.0)) % 3; }

  Obb box(double s) {
    Obb b;
    b.center = Vector3(rnd_.uniform(-s, s), rnd_.uniform(-s, s), rnd_.uniform(-s, s));
    b.axes = rnd_.rotation().toRotationMatrix();
    b.half = Vector3(rnd_.uniform(0.05, 1.0), rnd_.uniform(0.05, 1.0), rnd_.uniform(0.05, 1.0)) * s;
    return b;
  }

  Obb needle(double s, double thickness) {
    Obb b = box(s);
    const int axis = index();
    for (int i = 0; i < 3; ++i)
      if (i != axis) b.half[i] = thickness;
    return b;
  }

  // A random orthonormal frame whose column `k` is the unit vector u.
  Matrix3 frameWithColumn(const Vector3& u, int k) {
    const Vector3 v = u.cross(rnd_.unitVector()).normalized();
    const Vector3 w = u.cross(v);
    Matrix3 r;
    r.col(k) = u;
    r.col((k + 1) % 3) = v;
    r.col((k + 2) % 3) = w;
    return r;
  }

  // The same axes permuted and with signs flipped, so that every b_j is parallel to some a_i.
  Matrix3 permutedAxes(const Matrix3& a) {
    const int shift = index();
    Matrix3 r;
    for (int j = 0; j < 3; ++j) r.col(j) = (coin() ? 1.0 : -1.0) * a.col((j + shift) % 3);
    if (r.determinant() < 0.0) r.col(0) *= -1.0;
    return r;
  }

  BoxPair nested(double s) {
    BoxPair p;
    p.a = box(s);
    const double inner = p.a.half.minCoeff();
    p.b.axes = rnd_.rotation().toRotationMatrix();
    p.b.half = Vector3(rnd_.uniform(0.0, 0.28), rnd_.uniform(0.0, 0.28), rnd_.uniform(0.0, 0.28)) * inner;
    p.b.center =
        p.a.center + p.a.axes * (0.5 * inner *
                                 Vector3(rnd_.uniform(-1, 1), rnd_.uniform(-1, 1), rnd_.uniform(-1, 1)));  // B inside A
    if (coin()) std::swap(p.a, p.b);
    return p;
  }

  // Two long thin bars crossing at a random angle, offset along their common normal (a_0 x b_0, in general
  // not a face axis) by up to three bar widths: about half of them touch or cross.
  BoxPair crossedBars(double s) {
    BoxPair p;
    const double w = rnd_.uniform(0.01, 0.1) * s, length = s;
    p.a.axes = rnd_.rotation().toRotationMatrix();
    p.a.center = Vector3(rnd_.uniform(-s, s), rnd_.uniform(-s, s), rnd_.uniform(-s, s));
    p.a.half = Vector3(length, w, w);
    Vector3 dir = rnd_.unitVector();
    while (std::abs(dir.dot(p.a.axes.col(0))) > 0.99) dir = rnd_.unitVector();
    const Vector3 normal = p.a.axes.col(0).cross(dir).normalized();
    p.b.axes = frameWithColumn(dir, 0);
    p.b.half = Vector3(length, w * rnd_.uniform(0.2, 1.0), w * rnd_.uniform(0.2, 1.0));
    p.b.center = p.a.center + p.a.axes.col(0) * rnd_.uniform(-0.5, 0.5) * length + normal * rnd_.uniform(-3.0, 3.0) * w;
    return p;
  }

  // A needle (zero or nm thickness) through a plate (zero or thin), at a random angle; the needle's centre
  // lies within +-1.2 of its half length from the plate along its axis, so some miss.
  BoxPair needleThroughPlate(double s) {
    BoxPair p;
    p.a = needle(s, coin() ? 0.0 : 1e-6 * s);
    int axis = 0;
    p.a.half.maxCoeff(&axis);
    const Vector3 u = p.a.axes.col(axis);
    p.b.axes = frameWithColumn((u + rnd_.unitVector() * rnd_.uniform(0.0, 1.5)).normalized(),
                               2);  // plate normal near the needle axis
    p.b.half = Vector3(rnd_.uniform(0.3, 1.0) * s, rnd_.uniform(0.3, 1.0) * s, coin() ? 0.0 : 1e-3 * s);
    const double along = rnd_.uniform(-1.2, 1.2) * p.a.half[axis];
    const Vector3 on_plate = p.b.axes.col(0) * rnd_.uniform(-0.9, 0.9) * p.b.half[0] +
                             p.b.axes.col(1) * rnd_.uniform(-0.9, 0.9) * p.b.half[1];
    p.b.center = p.a.center + u * along - on_plate;
    return p;
  }

  Random rnd_;
};

}  // namespace aramis::test
