#include "aramis/collision/obb.hpp"

#include <algorithm>
#include <cmath>

namespace aramis::collision {

namespace {

// Rounding slack of every SAT comparison, relative to the pair's scale (docs/collision.md).
constexpr double kRoundingSlack = 64.0 * std::numeric_limits<double>::epsilon();

// Box B seen from box A: r(i, j) = u_i . v_j (the axes of B in A's frame are the columns of r), q = |r|,
// t = the centre of B in A's frame. Every SAT axis is evaluated from these 9 + 9 + 3 numbers.
struct Relative {
  Matrix3 r;
  Matrix3 q;
  Vector3 t;
  double slack;

  Relative(const Obb& a, const Obb& b) {
    const Vector3 d = b.center - a.center;
    for (int i = 0; i < 3; ++i) {
      const auto u = a.axes.col(i);
      for (int j = 0; j < 3; ++j) r(i, j) = u.dot(b.axes.col(j));
      t[i] = u.dot(d);
    }
    q = r.cwiseAbs();
    slack = kRoundingSlack * (std::abs(t[0]) + std::abs(t[1]) + std::abs(t[2]) + a.half.sum() + b.half.sum());
  }
};

// Face axis u_i of A: the centre distance is |t_i|; A projects to h_a,i, B to sum_j h_b,j |r_ij|.
inline double faceGapA(const Relative& rel, const Vector3& ha, const Vector3& hb, int i) {
  return std::abs(rel.t[i]) - ha[i] - rel.q.row(i).dot(hb) - rel.slack;
}

// Face axis v_j of B: the centre distance is |t . v_j| = |sum_i t_i r_ij|.
inline double faceGapB(const Relative& rel, const Vector3& ha, const Vector3& hb, int j) {
  return std::abs(rel.t.dot(rel.r.col(j))) - hb[j] - rel.q.col(j).dot(ha) - rel.slack;
}

// Edge axis L = u_i x v_j (in A's frame e_i x r.col(j)), not normalised: |L| = sin(angle(u_i, v_j)).
// t . L = t_i2 r_i1j - t_i1 r_i2j; A projects to h_a,i1 |r_i2j| + h_a,i2 |r_i1j| (|u_k . (u_i x v_j)| =
// |v_j . u_m|), B to h_b,j1 |r_ij2| + h_b,j2 |r_ij1|. Both radii and t . L scale with |L|. Returns the
// unnormalised gap; *length2 receives |L|^2 (computed from the two entries, accurate near parallel).
template <int I, int J>
inline double edgeGap(const Relative& rel, const Vector3& ha, const Vector3& hb, double* length2) {
  constexpr int i1 = (I + 1) % 3, i2 = (I + 2) % 3;
  constexpr int j1 = (J + 1) % 3, j2 = (J + 2) % 3;
  const Matrix3& r = rel.r;
  const Matrix3& q = rel.q;
  *length2 = r(i1, J) * r(i1, J) + r(i2, J) * r(i2, J);
  const double centre = std::abs(rel.t[i2] * r(i1, J) - rel.t[i1] * r(i2, J));
  return centre - ha[i1] * q(i2, J) - ha[i2] * q(i1, J) - hb[j1] * q(I, j2) - hb[j2] * q(I, j1) - rel.slack;
}

// Does edge axis (I, J) separate by more than tolerance? The normalised gap is gap / |L|, so the test is
// gap > tolerance * |L| with |L| in [0, 1]; the square root is only needed when gap lies between
// min(tolerance, 0) and max(tolerance, 0).
template <int I, int J>
inline bool edgeSeparates(const Relative& rel, const Vector3& ha, const Vector3& hb, double tolerance, double lo,
                          double hi) {
  double length2 = 0.0;
  const double gap = edgeGap<I, J>(rel, ha, hb, &length2);
  if (gap <= lo) return false;
  return gap > hi || gap > tolerance * std::sqrt(length2);
}

template <int I, int J>
inline void maxEdgeGap(const Relative& rel, const Vector3& ha, const Vector3& hb, double& best) {
  double length2 = 0.0;
  const double gap = edgeGap<I, J>(rel, ha, hb, &length2);
  if (length2 > 0.0) best = std::max(best, gap / std::sqrt(length2));
}

double clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

// Squared distance between segments p1q1 and p2q2 (Ericson, Real-Time Collision Detection 5.1.9), with
// points (zero-length edges of flat or needle boxes) and parallel segments handled.
double segmentDistance2(const Vector3& p1, const Vector3& q1, const Vector3& p2, const Vector3& q2) {
  const Vector3 d1 = q1 - p1, d2 = q2 - p2, w = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(w);
  double s = 0.0, t = 0.0;
  if (a <= 0.0 && e <= 0.0) return w.squaredNorm();
  if (a <= 0.0) {
    t = clamp01(f / e);
  } else {
    const double c = d1.dot(w);
    if (e <= 0.0) {
      s = clamp01(-c / a);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;  // |d1 x d2|^2 >= 0; near zero for (nearly) parallel segments
      s = denom > 1e-14 * a * e ? clamp01((b * f - c * e) / denom) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = clamp01(-c / a);
      } else if (t > 1.0) {
        t = 1.0;
        s = clamp01((b - c) / a);
      }
    }
  }
  return (w + s * d1 - t * d2).squaredNorm();
}

// Squared distance of a point (in the box frame) to the closed box [-half, half].
double pointBoxDistance2(const Vector3& p, const Vector3& half) {
  return (p.cwiseAbs() - half).cwiseMax(0.0).squaredNorm();
}

// Corner k of the box [-half, half] in its own frame (bit i of k: +half_i).
Vector3 localCorner(const Vector3& half, int k) {
  return {(k & 1) ? half.x() : -half.x(), (k & 2) ? half.y() : -half.y(), (k & 4) ? half.z() : -half.z()};
}

// The 12 edges of the box [-half, half] as corner index pairs: edges along axis i join corners that differ in
// bit i only.
constexpr std::array<std::array<int, 2>, 12> kEdges = {
    {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3}, {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}}};

}  // namespace

Obb Obb::fromPose(const Transform& frame_T_box, const Vector3& half_mm) {
  return {frame_T_box.translation(), frame_T_box.linear(), half_mm};
}

Obb Obb::transformed(const Transform& other_T_frame) const {
  return {other_T_frame * center, other_T_frame.linear() * axes, half};
}

std::array<Vector3, 8> Obb::corners() const {
  std::array<Vector3, 8> out;
  for (int k = 0; k < 8; ++k) out[static_cast<std::size_t>(k)] = center + axes * localCorner(half, k);
  return out;
}

bool Obb::contains(const Vector3& p, double tolerance_mm) const {
  const Vector3 local = axes.transpose() * (p - center);
  return ((local.cwiseAbs() - half).array() <= tolerance_mm).all();
}

bool intersects(const Obb& a, const Obb& b, double tolerance_mm) {
  const Relative rel(a, b);
  const Vector3& ha = a.half;
  const Vector3& hb = b.half;
  // Face normals first: they separate most disjoint pairs and need no square root.
  for (int i = 0; i < 3; ++i)
    if (faceGapA(rel, ha, hb, i) > tolerance_mm) return false;
  for (int j = 0; j < 3; ++j)
    if (faceGapB(rel, ha, hb, j) > tolerance_mm) return false;
  const double lo = std::min(tolerance_mm, 0.0), hi = std::max(tolerance_mm, 0.0);
  const double tol = tolerance_mm;
  return !(edgeSeparates<0, 0>(rel, ha, hb, tol, lo, hi) || edgeSeparates<0, 1>(rel, ha, hb, tol, lo, hi) ||
           edgeSeparates<0, 2>(rel, ha, hb, tol, lo, hi) || edgeSeparates<1, 0>(rel, ha, hb, tol, lo, hi) ||
           edgeSeparates<1, 1>(rel, ha, hb, tol, lo, hi) || edgeSeparates<1, 2>(rel, ha, hb, tol, lo, hi) ||
           edgeSeparates<2, 0>(rel, ha, hb, tol, lo, hi) || edgeSeparates<2, 1>(rel, ha, hb, tol, lo, hi) ||
           edgeSeparates<2, 2>(rel, ha, hb, tol, lo, hi));
}

double separatingGap(const Obb& a, const Obb& b) {
  const Relative rel(a, b);
  const Vector3& ha = a.half;
  const Vector3& hb = b.half;
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) best = std::max(best, faceGapA(rel, ha, hb, i));
  for (int j = 0; j < 3; ++j) best = std::max(best, faceGapB(rel, ha, hb, j));
  maxEdgeGap<0, 0>(rel, ha, hb, best);
  maxEdgeGap<0, 1>(rel, ha, hb, best);
  maxEdgeGap<0, 2>(rel, ha, hb, best);
  maxEdgeGap<1, 0>(rel, ha, hb, best);
  maxEdgeGap<1, 1>(rel, ha, hb, best);
  maxEdgeGap<1, 2>(rel, ha, hb, best);
  maxEdgeGap<2, 0>(rel, ha, hb, best);
  maxEdgeGap<2, 1>(rel, ha, hb, best);
  maxEdgeGap<2, 2>(rel, ha, hb, best);
  return best;
}

double separation(const Obb& a, const Obb& b) {
  if (intersects(a, b, 0.0)) return 0.0;
  // Work in A's frame, where A is the axis-aligned box [-h_a, h_a].
  const Relative rel(a, b);
  std::array<Vector3, 8> ca, cb;
  for (int k = 0; k < 8; ++k) {
    ca[static_cast<std::size_t>(k)] = localCorner(a.half, k);
    cb[static_cast<std::size_t>(k)] = rel.t + rel.r * localCorner(b.half, k);
  }
  double best = std::numeric_limits<double>::infinity();
  // Corners of B against box A, corners of A against box B (in B's frame: r^T (p - t)).
  for (const Vector3& p : cb) best = std::min(best, pointBoxDistance2(p, a.half));
  for (const Vector3& p : ca) best = std::min(best, pointBoxDistance2(rel.r.transpose() * (p - rel.t), b.half));
  // Edge against edge.
  for (const auto& ea : kEdges) {
    const Vector3& p1 = ca[static_cast<std::size_t>(ea[0])];
    const Vector3& q1 = ca[static_cast<std::size_t>(ea[1])];
    for (const auto& eb : kEdges)
      best = std::min(
          best, segmentDistance2(p1, q1, cb[static_cast<std::size_t>(eb[0])], cb[static_cast<std::size_t>(eb[1])]));
  }
  return std::sqrt(best);
}

double Aabb::distance(const Aabb& other) const {
  const Vector3 gap = (min - other.max).cwiseMax(other.min - max).cwiseMax(0.0);
  return gap.norm();
}

}  // namespace aramis::collision
