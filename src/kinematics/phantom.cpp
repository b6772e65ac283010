#include "aramis/kinematics/phantom.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace aramis::kinematics {

namespace {

constexpr double kReachTolMm = 1e-9;   // positions this far beyond full stretch/fold count as reachable
constexpr double kAxisTolMm = 1e-12;   // closer to the axis of servo 1 q1 is undetermined
constexpr double kLimitTolRad = 1e-9;  // IK results this close to a limit are clamped onto it
constexpr double kFadeSnap = 1e-9;     // relative: a summed elapsed time this close to the duration ends the ramp
constexpr int kMaxEquivalents = 4;     // 2*pi representatives per joint kept by the IK

void requireGeometry(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("PHANToM geometry: " + what);
}

bool validLimits(const JointLimits& l) {
  return std::isfinite(l.min_rad) && std::isfinite(l.max_rad) && l.min_rad < l.max_rad;
}

// Every q + 2*pi*k within the limits (clamped onto a limit within kLimitTolRad).
int equivalents(double q, const JointLimits& l, std::array<double, kMaxEquivalents>& out) {
  int n = 0;
  const double first = q + 2.0 * kPi * std::ceil((l.min_rad - kLimitTolRad - q) / (2.0 * kPi));
  for (double v = first; v <= l.max_rad + kLimitTolRad && n < kMaxEquivalents; v += 2.0 * kPi) {
    out[static_cast<std::size_t>(n++)] = std::clamp(v, l.min_rad, l.max_rad);
  }
  return n;
}

double jointDistance(const PhantomArmJoints& a, const PhantomArmJoints& b) { return (a - b).cwiseAbs().maxCoeff(); }

// The natural elbow branch of the device: the forearm hangs below the line of the
// upper arm (elbow angle q3 - q2 - 90 deg in (-180, 0) deg).
bool naturalBranch(const PhantomArmJoints& q) { return std::cos(q[2] - q[1]) > 0.0; }

}  // namespace

const char* toString(ServoStatus s) {
  switch (s) {
    case ServoStatus::Ok: return "ok";
    case ServoStatus::NearAxis: return "switched off: wrist near the axis of servo 1";
    case ServoStatus::InvalidInput: return "switched off: non-finite force or joints";
  }
  return "unknown";
}

PhantomKinematics::PhantomKinematics(const PhantomGeometry& geometry)
    : geometry_(geometry), flip_(geometry.upside_down ? -1.0 : 1.0) {
  requireGeometry(std::isfinite(geometry.l1_mm) && geometry.l1_mm > 0.0, "l1 must be positive");
  requireGeometry(std::isfinite(geometry.l2_mm) && geometry.l2_mm > 0.0, "l2 must be positive");
  requireGeometry(std::isfinite(geometry.l3_mm) && geometry.l3_mm >= 0.0, "l3 must not be negative");
  for (const JointLimits& l : geometry.limits) requireGeometry(validLimits(l), "joint limits need min < max");
  requireGeometry(std::isfinite(geometry.max_force_n) && geometry.max_force_n > 0.0, "max force must be positive");
  requireGeometry(std::isfinite(geometry.singularity_radius_mm) && geometry.singularity_radius_mm >= 0.0,
                  "singularity radius must not be negative");
  requireGeometry(std::isfinite(geometry.servo_rate_hz) && geometry.servo_rate_hz > 0.0, "servo rate must be positive");
}

// Upright -> mounted frame (and back: the flip about z_P is its own inverse).
Vector3 PhantomKinematics::mount(const Vector3& upright) const {
  return {flip_ * upright.x(), flip_ * upright.y(), upright.z()};
}

Vector3 PhantomKinematics::forward(const PhantomArmJoints& q) const {
  const double l1 = geometry_.l1_mm, l2 = geometry_.l2_mm;
  const double d = l1 * std::cos(q[1]) + l2 * std::sin(q[2]);  // eq. 3.1
  return mount({std::cos(q[0]) * d, std::sin(q[0]) * d, l1 * std::sin(q[1]) - l2 * std::cos(q[2])});
}

Vector3 PhantomKinematics::elbow(const PhantomArmJoints& q) const {
  const double a = geometry_.l1_mm * std::cos(q[1]);
  return mount({std::cos(q[0]) * a, std::sin(q[0]) * a, geometry_.l1_mm * std::sin(q[1])});
}

Matrix3 PhantomKinematics::jacobian(const PhantomArmJoints& q) const {
  const double l1 = geometry_.l1_mm, l2 = geometry_.l2_mm;
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double c3 = std::cos(q[2]), s3 = std::sin(q[2]);
  const double d = l1 * c2 + l2 * s3;
  Matrix3 j;
  // Column 1: rotation about z_P moves the wrist along the horizontal tangent (length d).
  // Column 2: the upper arm translates the forearm (parallelogram), speed l1 normal to the upper arm.
  // Column 3: the forearm turns about the elbow, speed l2 normal to the forearm.
  j << -s1 * d, -c1 * l1 * s2, c1 * l2 * c3,  //
      c1 * d, -s1 * l1 * s2, s1 * l2 * c3,    //
      0.0, l1 * c2, l2 * s3;
  j.row(0) *= flip_;
  j.row(1) *= flip_;
  return j;
}

double PhantomKinematics::axisDistance(const PhantomArmJoints& q) const {
  return std::abs(geometry_.l1_mm * std::cos(q[1]) + geometry_.l2_mm * std::sin(q[2]));
}

bool PhantomKinematics::withinLimits(const PhantomArmJoints& q, double tolerance) const {
  for (int i = 0; i < kPhantomArmDof; ++i) {
    if (!geometry_.limits[static_cast<std::size_t>(i)].contains(q[i], tolerance)) return false;
  }
  return true;
}

// All 2*pi representatives of a geometric solution within the limits.
void PhantomKinematics::pushEquivalents(const PhantomArmJoints& q, PhantomIkSolutions& out) const {
  std::array<std::array<double, kMaxEquivalents>, kPhantomArmDof> reps{};
  std::array<int, kPhantomArmDof> n{};
  for (std::size_t i = 0; i < kPhantomArmDof; ++i) {
    n[i] = equivalents(q[static_cast<int>(i)], geometry_.limits[i], reps[i]);
    if (n[i] == 0) {
      if (out.blocked_joint < 0) out.blocked_joint = static_cast<int>(i);
      return;
    }
  }
  for (int a = 0; a < n[0]; ++a)
    for (int b = 0; b < n[1]; ++b)
      for (int c = 0; c < n[2]; ++c)
        out.push({reps[0][static_cast<std::size_t>(a)], reps[1][static_cast<std::size_t>(b)],
                  reps[2][static_cast<std::size_t>(c)]});
}

// The planar two-link problem in the vertical plane of q1 (upright frame): the wrist
// is at signed distance d from the axis and height z. Both elbow branches.
void PhantomKinematics::solveWithQ1(const Vector3& p_upright, double q1, PhantomIkSolutions& out,
                                    bool& geometric) const {
  const double l1 = geometry_.l1_mm, l2 = geometry_.l2_mm;
  const double d = std::cos(q1) * p_upright.x() + std::sin(q1) * p_upright.y();
  const double z = p_upright.z();
  const double r = std::hypot(d, z);
  const double outer = l1 + l2 - r;            // > 0 inside full stretch
  const double inner = r - std::abs(l1 - l2);  // > 0 outside full fold
  if (outer < -kReachTolMm || inner < -kReachTolMm) return;
  geometric = true;
  // Heron: 4 l1 l2 |sin(elbow)| = sqrt((l1+l2-r)(l1+l2+r)(r-|l1-l2|)(r+|l1-l2|)), accurate near
  // the stretched and folded postures where an acos of the law of cosines is not.
  const double heron = std::sqrt(std::max(outer, 0.0) * (l1 + l2 + r) * std::max(inner, 0.0) * (r + std::abs(l1 - l2)));
  const double cos_term = r * r - l1 * l1 - l2 * l2;  // 2 l1 l2 cos(elbow)
  for (const double sign : {-1.0, 1.0}) {
    if (sign > 0.0 && heron == 0.0) break;  // the two branches coincide
    // Elbow angle: forearm direction minus upper arm direction, delta = q3 - q2 - pi/2.
    const double delta = std::atan2(sign * heron, cos_term);
    const double q2 = std::atan2(z, d) - std::atan2(l2 * std::sin(delta), l1 + l2 * std::cos(delta));
    const double q3 = q2 + delta + 0.5 * kPi;
    pushEquivalents({wrapAngle(q1), wrapAngle(q2), wrapAngle(q3)}, out);
  }
}

IkStatus PhantomKinematics::inverseAll(const Vector3& p_mm, PhantomIkSolutions& out) const {
  out.clear();
  if (!p_mm.allFinite()) return IkStatus::InvalidInput;
  const Vector3 u = mount(p_mm);
  bool geometric = false;
  if (std::hypot(u.x(), u.y()) <= kAxisTolMm) {
    // On the axis of servo 1 every q1 is a solution: report the one nearest to 0.
    solveWithQ1(u, std::clamp(0.0, geometry_.limits[0].min_rad, geometry_.limits[0].max_rad), out, geometric);
  } else {
    // The wrist lies in the vertical plane of q1, in front of (d > 0) or behind (d < 0) the axis.
    const double q1 = std::atan2(u.y(), u.x());
    solveWithQ1(u, q1, out, geometric);
    solveWithQ1(u, q1 + kPi, out, geometric);
  }
  if (!out.empty()) return IkStatus::Ok;
  return geometric ? IkStatus::OutOfLimits : IkStatus::Unreachable;
}

PhantomIkResult PhantomKinematics::pick(const Vector3& p_mm, const PhantomArmJoints* reference) const {
  PhantomIkResult result;
  PhantomIkSolutions all;
  result.status = inverseAll(p_mm, all);
  result.blocked_joint = all.blocked_joint;
  if (result.status != IkStatus::Ok) return result;
  if (reference && std::hypot(p_mm.x(), p_mm.y()) <= kAxisTolMm && reference->allFinite() &&
      geometry_.limits[0].contains((*reference)[0])) {
    // On the axis q1 is free: keep the reference's and solve the plane again.
    PhantomIkSolutions keep;
    bool geometric = false;
    solveWithQ1(mount(p_mm), (*reference)[0], keep, geometric);
    if (!keep.empty()) all = keep;
  }
  result.solutions = all.size();
  int best = 0;
  double best_score = std::numeric_limits<double>::infinity();
  for (int i = 0; i < all.size(); ++i) {
    const PhantomArmJoints& q = all[i];
    const double score =
        reference ? jointDistance(q, *reference) : (naturalBranch(q) ? 0.0 : 10.0) + q.cwiseAbs().maxCoeff();
    if (score < best_score) {
      best_score = score;
      best = i;
    }
  }
  result.q = all[best];
  return result;
}

PhantomIkResult PhantomKinematics::inverse(const Vector3& p_mm) const { return pick(p_mm, nullptr); }

PhantomIkResult PhantomKinematics::inverseNearest(const Vector3& p_mm, const PhantomArmJoints& reference) const {
  return pick(p_mm, &reference);
}

Transform PhantomKinematics::stylusPose(const PhantomEncoders& e) const {
  // Forearm frame N (z_N from the elbow to the wrist), then the Z-Y-Z gimbal.
  Matrix3 r = rotZ(e[0]) * rotY(kPi - e[2]) * rotZ(e[3]) * rotY(e[4]) * rotZ(e[5]);
  r.row(0) *= flip_;
  r.row(1) *= flip_;
  return makeTransform(r, forward(e.head<3>()));
}

ServoTorques PhantomKinematics::servoTorques(const Vector3& force_n, const PhantomArmJoints& q) const {
  ServoTorques out;
  if (!force_n.allFinite() || !q.allFinite()) return out;
  out.axis_distance_mm = axisDistance(q);
  Vector3 f = force_n;
  // Clamp the magnitude, keep the direction (normalise via the largest component so
  // that huge finite requests do not overflow the norm).
  const double largest = f.cwiseAbs().maxCoeff();
  if (largest > 0.0 && largest * (f / largest).norm() > geometry_.max_force_n) {
    f = (f / largest).normalized() * geometry_.max_force_n;
    out.clamped = true;
  }
  if (out.axis_distance_mm < geometry_.singularity_radius_mm) {
    out.status = ServoStatus::NearAxis;
    return out;
  }
  // Virtual work: tau . dq = F . dp for every dq, so tau = J^T F; normalised to 1 N at l1.
  out.torque_nmm = jacobian(q).transpose() * f;
  out.sigma = out.torque_nmm / geometry_.l1_mm;
  out.force_n = f;
  out.status = ServoStatus::Ok;
  return out;
}

std::optional<Matrix3> PhantomKinematics::forceBasis(const PhantomArmJoints& q) const {
  if (!q.allFinite()) return std::nullopt;
  const Matrix3 j = jacobian(q);
  const double l1 = geometry_.l1_mm, l2 = geometry_.l2_mm;
  // |det J| = l1 l2 |d cos(q2 - q3)|: zero on the axis and for the stretched or folded arm.
  if (std::abs(j.determinant()) <= 1e-12 * l1 * l2 * (l1 + l2)) return std::nullopt;
  return Matrix3(l1 * j.transpose().inverse());
}

// --- Force fade-in ---------------------------------------------------------------------

ForceFadeIn::ForceFadeIn(double duration_s) : duration_s_(duration_s) {
  if (!std::isfinite(duration_s) || duration_s < 0.0)
    throw std::invalid_argument("force fade-in duration must be finite and non-negative");
}

void ForceFadeIn::start() {
  elapsed_s_ = 0.0;
  active_ = true;
}

void ForceFadeIn::stop() {
  elapsed_s_ = 0.0;
  active_ = false;
}

double ForceFadeIn::step(double dt_s) {
  if (!active_) return 0.0;
  if (std::isfinite(dt_s) && dt_s > 0.0) elapsed_s_ = std::min(elapsed_s_ + dt_s, duration_s_);
  // Summing servo periods in floating point may end a hair short of the duration.
  if (elapsed_s_ >= duration_s_ * (1.0 - kFadeSnap)) elapsed_s_ = duration_s_;
  return factor();
}

double ForceFadeIn::update(bool forces_on, double dt_s) {
  if (!forces_on) {
    stop();
    return 0.0;
  }
  if (!active_) start();
  return step(dt_s);
}

double ForceFadeIn::scaleAt(double elapsed_s) const {
  if (!(elapsed_s >= 0.0)) return 0.0;  // also NaN
  if (elapsed_s >= duration_s_) return 1.0;
  return elapsed_s / duration_s_;
}

// --- Rigid contacts ---------------------------------------------------------------------

double contactSigmoid(double penetration_mm, double hardness_per_mm) {
  const double z = hardness_per_mm * penetration_mm;
  if (std::isnan(z)) return 0.0;
  // exp of a non-positive argument only: no overflow, and 1 - f never cancels badly.
  if (z >= 0.0) return 1.0 / (1.0 + std::exp(-z));
  const double e = std::exp(z);
  return e / (1.0 + e);
}

double contactForce(double penetration_mm, double hardness_per_mm, double max_force_n) {
  return max_force_n * contactSigmoid(penetration_mm, hardness_per_mm);
}

}  // namespace aramis::kinematics
