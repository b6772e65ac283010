#include "aramis/kinematics/trocar.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace aramis::kinematics {

namespace {

constexpr double kDegenerate = 1e-9;

// W0 = [e_z e_x e_y]: the wrist frame at zero joints has x along the shaft and
// z (the pitch axis z_M) along y of the instrument base.
Matrix3 wristBase() {
  Matrix3 w;
  w.col(0) = Vector3::UnitZ();
  w.col(1) = Vector3::UnitX();
  w.col(2) = Vector3::UnitY();
  return w;
}

// Thesis 3.3.4 (fig. 3.15): the flange's roll reference from Z-Y-Z Euler angles
// of the shaft axis s with the last angle gamma_F = 0.
Matrix3 rollReference(const Vector3& s) {
  const double alpha = std::atan2(s.y(), s.x());
  const double beta = std::atan2(std::hypot(s.x(), s.y()), s.z());
  return rotZ(alpha) * rotY(beta);
}

double signedAngle(const Vector3& from, const Vector3& to, const Vector3& axis) {
  return std::atan2(from.cross(to).dot(axis), from.dot(to));
}

}  // namespace

const char* toString(TrocarStatus s) {
  switch (s) {
    case TrocarStatus::Ok: return "ok";
    case TrocarStatus::PortSingular: return "tip on the port";
    case TrocarStatus::InsertionTooShallow: return "insertion too shallow";
    case TrocarStatus::InsertionTooDeep: return "insertion too deep";
    case TrocarStatus::OutOfLimits: return "instrument joint limit";
    case TrocarStatus::InvalidInput: return "invalid pose";
  }
  return "unknown";
}

Matrix3 Excentricity::tilt(double shaft_length_mm) const {
  return rotX(std::asin(dx_mm / shaft_length_mm)) * rotY(std::asin(dy_mm / shaft_length_mm));
}

TrocarKinematics::TrocarKinematics(const InstrumentGeometry& geometry, const Vector3& port_mm,
                                   const Excentricity& excentricity, bool robot_roll)
    : geometry_(geometry),
      port_(port_mm),
      tilt_(excentricity.tilt(geometry.shaft_length_mm)),
      robot_roll_(robot_roll) {}

Transform TrocarKinematics::tipPose(const Transform& basis_T_flange, const InstrumentJoints& joints) const {
  return instrumentFrames(basis_T_flange, joints)[2];
}

std::array<Transform, 3> TrocarKinematics::instrumentFrames(const Transform& basis_T_flange,
                                                            const InstrumentJoints& joints) const {
  const Transform base = basis_T_flange * makeTransform(tilt_ * rotZ(joints.roll_rad), Vector3::Zero());
  const Transform wrist =
      base * makeTransform(wristBase() * rotZ(joints.pitch_rad), Vector3(0.0, 0.0, geometry_.shaft_length_mm));
  const Transform tip = wrist * makeTransform(rotY(joints.yaw_rad), Vector3(geometry_.wrist_length_mm, 0.0, 0.0));
  return {base, wrist, tip};
}

// One of the two yaw branches. The pitch axis z_M is perpendicular to the yaw
// axis y_V and to the plane through port, wrist joint and tip, so
// z_M = sign * y_V x (V - P) / |...|; everything else follows in closed form.
// (The thesis reaches the same pitch by the triangle of fig. 3.14.)
bool TrocarKinematics::solveBranch(const Transform& tip, double sign, TrocarSolution& out) const {
  const Matrix3& r = tip.linear();
  const Vector3 v = tip.translation();
  Vector3 u = (v - port_).normalized();  // without a wrist the view axis is the shaft
  Vector3 pitch_axis = r.col(2);         // z_V, the axis W0 maps e_y of the base onto
  double yaw = 0.0;
  if (geometry_.has_wrist) {
    pitch_axis = r.col(1).cross(v - port_);
    if (pitch_axis.norm() < kDegenerate) return false;
    pitch_axis = sign * pitch_axis.normalized();
    yaw = std::atan2(-pitch_axis.dot(r.col(0)), pitch_axis.dot(r.col(2)));
    u = std::cos(yaw) * r.col(0) + std::sin(yaw) * r.col(2);  // wrist link direction, L -> V
  }
  const Vector3 l_point = v - geometry_.wrist_length_mm * u;
  const Vector3 shaft = l_point - port_;
  out.insertion_mm = shaft.norm();
  if (out.insertion_mm < kDegenerate) return false;
  const Vector3 s = shaft / out.insertion_mm;
  out.view_error_rad = geometry_.has_wrist ? 0.0 : std::acos(std::clamp(s.dot(r.col(0)), -1.0, 1.0));
  const double pitch = geometry_.has_wrist ? signedAngle(s, u, pitch_axis) : 0.0;
  // Shaft roll: from the flange's reference to the required pitch axis.
  const Matrix3 reference = rollReference(s);
  const double roll_total = signedAngle(reference.col(1), pitch_axis, s);
  const double robot_share = robot_roll_ ? roll_total : 0.0;
  out.joints = {yaw, pitch, roll_total - robot_share};
  out.wrist_point_mm = l_point;
  out.basis_T_flange =
      makeTransform(reference * rotZ(robot_share) * tilt_.transpose(), l_point - geometry_.shaft_length_mm * s);
  return true;
}

namespace {

// The shaft roll turned by whole turns to the one nearest `hint` within the limits: the same pose, reached by
// turning on instead of spinning back through 360 degrees where the roll passes +-180 (the EndoWrist rolls
// +-270 deg). Unchanged where no turn lies within the limits.
double rollNear(double roll, double hint, const JointLimits& limits) {
  double best = roll;
  bool found = limits.contains(roll);
  for (int k = -2; k <= 2; ++k) {
    const double r = roll + 2.0 * kPi * k;
    if (!limits.contains(r) || (found && std::abs(r - hint) >= std::abs(best - hint))) continue;
    best = r;
    found = true;
  }
  return best;
}

}  // namespace

TrocarSolution TrocarKinematics::solve(const Transform& basis_T_tip, const InstrumentJoints& hint) const {
  TrocarSolution best;
  const Matrix3& r = basis_T_tip.linear();
  if (!basis_T_tip.translation().allFinite() || !r.allFinite() ||
      (r.transpose() * r - Matrix3::Identity()).cwiseAbs().maxCoeff() > 1e-6) {
    best.message = "invalid tip pose: non-finite values or a rotation that is not orthonormal";
    return best;
  }
  double best_cost = 0.0;
  bool have = false;
  for (double sign : {1.0, -1.0}) {
    if (!geometry_.has_wrist && sign < 0.0) break;  // one solution without a wrist
    TrocarSolution s;
    if (!solveBranch(basis_T_tip, sign, s)) continue;
    if (std::isfinite(hint.roll_rad)) s.joints.roll_rad = rollNear(s.joints.roll_rad, hint.roll_rad, geometry_.roll);
    s.status = classify(s);
    const double cost =
        std::abs(wrapAngle(s.joints.yaw_rad - hint.yaw_rad)) + std::abs(wrapAngle(s.joints.pitch_rad - hint.pitch_rad));
    // A valid branch beats an invalid one; among equals the one nearer the hint.
    if (!have || (s.ok() && !best.ok()) || (s.ok() == best.ok() && cost < best_cost)) {
      best = s;
      best_cost = cost;
      have = true;
    }
  }
  if (!have) {
    best.status = TrocarStatus::PortSingular;
    best.message = "tip pose degenerate for the port: the yaw axis points at the port or the wrist sits in it";
  } else if (!best.ok()) {
    best.message = describe(best);
  }
  return best;
}

TrocarStatus TrocarKinematics::classify(const TrocarSolution& s) const {
  const InstrumentGeometry& g = geometry_;
  if (s.view_error_rad > 1e-6) return TrocarStatus::OutOfLimits;
  if (s.insertion_mm < g.min_insertion_mm) return TrocarStatus::InsertionTooShallow;
  if (s.insertion_mm > g.shaft_length_mm - g.min_outside_mm) return TrocarStatus::InsertionTooDeep;
  if (!g.yaw.contains(s.joints.yaw_rad) || !g.pitch.contains(s.joints.pitch_rad) || !g.roll.contains(s.joints.roll_rad))
    return TrocarStatus::OutOfLimits;
  return TrocarStatus::Ok;
}

// The message is built only for a failure: streams are too slow for the 1 kHz path.
std::string TrocarKinematics::describe(const TrocarSolution& s) const {
  std::ostringstream os;
  const InstrumentGeometry& g = geometry_;
  if (s.view_error_rad > 1e-6) {
    os << "an instrument without a wrist looks along its shaft: the requested axis is " << rad2deg(s.view_error_rad)
       << " deg off the line from the port";
  } else if (s.status == TrocarStatus::InsertionTooShallow) {
    os << "wrist joint only " << s.insertion_mm << " mm beyond the port (at least " << g.min_insertion_mm << ")";
  } else if (s.status == TrocarStatus::InsertionTooDeep) {
    os << "insertion " << s.insertion_mm << " mm leaves less than " << g.min_outside_mm << " mm of shaft outside";
  } else if (!g.yaw.contains(s.joints.yaw_rad) || !g.pitch.contains(s.joints.pitch_rad)) {
    os << "wrist needs yaw " << rad2deg(s.joints.yaw_rad) << " deg, pitch " << rad2deg(s.joints.pitch_rad)
       << " deg, outside [" << rad2deg(g.yaw.min_rad) << ", " << rad2deg(g.yaw.max_rad) << "] / ["
       << rad2deg(g.pitch.min_rad) << ", " << rad2deg(g.pitch.max_rad) << "] deg";
  } else if (!g.roll.contains(s.joints.roll_rad)) {
    os << "shaft roll " << rad2deg(s.joints.roll_rad) << " deg outside [" << rad2deg(g.roll.min_rad) << ", "
       << rad2deg(g.roll.max_rad) << "] deg";
  }
  return os.str();
}

Vector3 gaugeToBasis(const Matrix3& basis_R_gauge, const Vector3& force_gauge_n) {
  return basis_R_gauge * force_gauge_n;
}

Vector3 basisToPhantom(const Matrix3& basis_R_phantom, const Vector3& force_basis_n) {
  return basis_R_phantom.transpose() * force_basis_n;
}

}  // namespace aramis::kinematics
