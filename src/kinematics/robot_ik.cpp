#include "aramis/kinematics/robot_ik.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace aramis::kinematics {

namespace {

constexpr double kSingular = 1e-10;  // below this |sin| a branch pair degenerates

bool isRightAngle(double alpha) { return std::abs(std::abs(alpha) - kPi / 2.0) < 1e-9; }

void requireSphericalWrist(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("closed-form IK needs a spherical-wrist arm: " + what);
}

Matrix3 dhRotation(const Angle& theta, const Angle& alpha) {
  const double ct = theta.c, st = theta.s, ca = alpha.c, sa = alpha.s;
  Matrix3 r;
  r << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,   //
      0.0, sa, ca;
  return r;
}

bool validRotation(const Matrix3& r) {
  return r.allFinite() && (r.transpose() * r - Matrix3::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         r.determinant() > 0.0;
}

}  // namespace

const char* toString(IkStatus s) {
  switch (s) {
    case IkStatus::Ok: return "ok";
    case IkStatus::Unreachable: return "unreachable";
    case IkStatus::OutOfLimits: return "out of joint limits";
    case IkStatus::InvalidInput: return "invalid pose";
  }
  return "unknown";
}

SphericalWristIk::SphericalWristIk(const DhChain& chain) : chain_(chain), base_inv_(chain.base().inverse()) {
  const auto& r = chain.standardRows();
  requireSphericalWrist(isRightAngle(r[0].alpha_rad), "alpha_1 must be +-90 deg");
  requireSphericalWrist(std::abs(r[1].alpha_rad) < 1e-9, "alpha_2 must be 0 (parallel shoulder and elbow axes)");
  requireSphericalWrist(isRightAngle(r[2].alpha_rad), "alpha_3 must be +-90 deg");
  requireSphericalWrist(isRightAngle(r[3].alpha_rad), "alpha_4 must be +-90 deg");
  requireSphericalWrist(isRightAngle(r[4].alpha_rad), "alpha_5 must be +-90 deg");
  requireSphericalWrist(r[3].a_mm == 0.0 && r[4].a_mm == 0.0 && r[4].d_mm == 0.0 && r[5].a_mm == 0.0,
                        "a_4, a_5, d_5 and a_6 must be 0 (axes 4-6 meet in one point)");
  requireSphericalWrist(r[1].a_mm > 0.0, "a_2 (upper arm) must be positive");
  for (const DhRow& row : r) requireSphericalWrist(row.sign == 1.0 || row.sign == -1.0, "joint sign must be +1 or -1");
  s1_ = std::sin(r[0].alpha_rad);
  s3_ = std::sin(r[2].alpha_rad);
  s4_ = std::sin(r[3].alpha_rad);
  s5_ = std::sin(r[4].alpha_rad);
  d1_ = r[0].d_mm;
  a1_ = r[0].a_mm;
  a2_ = r[1].a_mm;
  a3_ = r[2].a_mm;
  d4_ = r[3].d_mm;
  d6_ = r[5].d_mm;
  lateral_ = r[1].d_mm + r[2].d_mm;
  r_alpha6_t_ = rotX(r[5].alpha_rad).transpose();
  for (int i = 0; i < kRobotDof; ++i) alpha_[i] = Angle::of(r[i].alpha_rad);
  forearm_ = std::hypot(a3_, d4_);
  phi_v_ = Angle::of(std::atan2(-s3_ * d4_, a3_));
  reach_min_ = std::abs(a2_ - forearm_);
  reach_max_ = a2_ + forearm_;
}

IkStatus SphericalWristIk::solveAll(const Transform& robot_T_flange, IkSolutions& out) const {
  return solveDh(robot_T_flange, nullptr, out);
}

IkStatus SphericalWristIk::solveDh(const Transform& robot_T_flange, const Joints* reference, IkSolutions& out,
                                   bool nearest_only) const {
  out.clear();
  if (!robot_T_flange.translation().allFinite() || !validRotation(robot_T_flange.linear()))
    return IkStatus::InvalidInput;
  const Transform t = base_inv_ * robot_T_flange;
  const Vector3 z5 = t.linear() * (r_alpha6_t_ * Vector3::UnitZ());
  const Vector3 w = t.translation() - d6_ * z5;  // wrist centre
  const double r2 = w.x() * w.x() + w.y() * w.y();
  const double rho2 = r2 - lateral_ * lateral_;
  if (rho2 < -1e-9) return IkStatus::Unreachable;
  const double rho_abs = std::sqrt(std::max(rho2, 0.0));
  bool any_geometric = false;
  ArmSolution arms[4];
  int arm_count = 0;
  for (int sh = 0; sh < 2; ++sh) {
    const double rho = sh == 0 ? rho_abs : -rho_abs;
    // theta_1 = atan2(w_y, w_x) - atan2(-s1 h, rho), kept as (cos, sin).
    Angle theta1{(w.x() * rho - s1_ * lateral_ * w.y()) / r2, (w.y() * rho + s1_ * lateral_ * w.x()) / r2};
    if (r2 < kSingular * kSingular) {
      // Wrist centre on axis 1: theta_1 is free; keep the current one.
      theta1 = Angle::of((reference ? chain_.theta(0, (*reference)[0]) : 0.0) + (sh == 1 ? kPi : 0.0));
    }
    const double px = rho - a1_;
    const double py = s1_ * (w.z() - d1_);
    const double cos_e = (px * px + py * py - a2_ * a2_ - forearm_ * forearm_) / (2.0 * a2_ * forearm_);
    if (std::abs(cos_e) > 1.0 + 1e-12) continue;
    any_geometric = true;
    JointCandidates cand[kRobotDof];
    if (!candidates(0, theta1.rad(), cand[0], out)) continue;
    const double c = std::clamp(cos_e, -1.0, 1.0);
    const double s_abs = std::sqrt(std::max(0.0, 1.0 - c * c));
    for (int el = 0; el < 2; ++el) {
      const Angle e{c, el == 0 ? s_abs : -s_abs};  // theta_3 + phi_v
      const Angle theta3 = e.minus(phi_v_);
      const double bx = a2_ + forearm_ * e.c, by = forearm_ * e.s;
      const Angle theta2 = Angle::between(bx, by, px, py);  // atan2(py, px) - atan2(by, bx)
      const double ex = a2_ * theta2.c, ey = a2_ * theta2.s;
      const bool elbow_down = !(s1_ * px * (px * ey - py * ex) > 0.0);
      if (candidates(1, theta2.rad(), cand[1], out) && candidates(2, theta3.rad(), cand[2], out))
        arms[arm_count++] = {{theta1, theta2, theta3}, {cand[0], cand[1], cand[2]}, Branch{sh == 1, elbow_down, false}};
      if (s_abs < kSingular) break;  // stretched or folded: both elbows coincide
    }
  }
  if (!any_geometric) return IkStatus::Unreachable;
  if (nearest_only && reference) {
    wristNearest(t, arms, arm_count, *reference, out);
  } else {
    for (int i = 0; i < arm_count; ++i) wristSolutions(t, arms[i], reference, out);
  }
  return out.empty() ? IkStatus::OutOfLimits : IkStatus::Ok;
}

// Branch and bound for the nearest solution: the distance of the first three
// joints bounds the total, so wrists are solved in order of that bound and the
// rest skipped once no arm solution can beat the best found.
void SphericalWristIk::wristNearest(const Transform& t, ArmSolution* arms, int count, const Joints& reference,
                                    IkSolutions& out) const {
  double bound[4] = {0.0, 0.0, 0.0, 0.0};
  int order[4] = {0, 1, 2, 3};
  for (int i = 0; i < count; ++i) {
    bound[i] = 0.0;
    for (int j = 0; j < 3; ++j) {
      double best = std::numeric_limits<double>::infinity();
      for (int k = 0; k < arms[i].cand[j].n; ++k) best = std::min(best, std::abs(arms[i].cand[j].v[k] - reference[j]));
      bound[i] += best * best;
    }
    order[i] = i;
  }
  for (int i = 1; i < count; ++i)  // insertion sort of at most four
    for (int k = i; k > 0 && bound[order[k]] < bound[order[k - 1]]; --k) std::swap(order[k], order[k - 1]);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count && bound[order[i]] < best; ++i) {
    const int first = out.size();
    wristSolutions(t, arms[order[i]], &reference, out);
    for (int k = first; k < out.size(); ++k) best = std::min(best, (out[k].q - reference).squaredNorm());
  }
}

void SphericalWristIk::wristSolutions(const Transform& base_T_flange, const ArmSolution& arm_solution,
                                      const Joints* reference, IkSolutions& out) const {
  const Angle* theta123 = arm_solution.theta;
  Branch branch = arm_solution.branch;
  JointCandidates arm[kRobotDof] = {arm_solution.cand[0], arm_solution.cand[1], arm_solution.cand[2], {}, {}, {}};
  // alpha_2 = 0, so links 2 and 3 rotate about parallel axes: R_13 = Rz(theta2 + theta3) Rx(alpha3).
  const Matrix3 r03 = dhRotation(theta123[0], alpha_[0]) * dhRotation(theta123[1].plus(theta123[2]), alpha_[2]);
  const Matrix3 m = r03.transpose() * base_T_flange.linear() * r_alpha6_t_;
  const double sin5_abs = std::hypot(m(0, 2), m(1, 2));
  Angle theta4;
  if (sin5_abs < kSingular) {
    // Axes 4 and 6 aligned: only theta_4 + theta_6 is determined; keep theta_4.
    theta4 = Angle::of(reference ? chain_.theta(3, (*reference)[3]) : 0.0);
  } else {
    theta4 = {s5_ * m(0, 2) / sin5_abs, s5_ * m(1, 2) / sin5_abs};
  }
  const Angle theta5{-s4_ * s5_ * m(2, 2), sin5_abs};
  const Matrix3 n = (dhRotation(theta4, alpha_[3]) * dhRotation(theta5, alpha_[4])).transpose() * m;
  const double th4 = theta4.rad(), th5 = theta5.rad(), th6 = std::atan2(n(1, 0), n(0, 0));
  if (candidates(3, th4, arm[3], out) && candidates(4, th5, arm[4], out) && candidates(5, th6, arm[5], out))
    emitSolutions(arm, branch, out);
  if (sin5_abs < kSingular) return;
  // The flipped wrist: (theta4 + pi, -theta5, theta6 + pi) gives the same
  // rotation when |alpha_4| = |alpha_5| = 90 deg (docs/kinematics.md).
  branch.wrist_flip = true;
  if (candidates(3, th4 + kPi, arm[3], out) && candidates(4, -th5, arm[4], out) &&
      candidates(5, th6 + kPi, arm[5], out))
    emitSolutions(arm, branch, out);
}

bool SphericalWristIk::candidates(int joint, double theta, JointCandidates& c, IkSolutions& out) const {
  // Controller values q + 2 pi k within the joint's limits (one for ranges
  // under a turn, up to three for the multi-turn axes).
  const double q = chain_.jointFromTheta(joint, theta);
  const JointLimits& l = chain_.limits(joint);
  constexpr double kTurn = 2.0 * kPi, kTol = 1e-9;
  double v = q + kTurn * std::ceil((l.min_rad - kTol - q) / kTurn);
  c.n = 0;
  for (; v <= l.max_rad + kTol && c.n < 3; v += kTurn) c.v[c.n++] = v;
  if (c.n == 0) {
    out.blocked_joint = joint;
    out.blocked_value_rad = wrapAngle(q);
  }
  return c.n > 0;
}

void SphericalWristIk::emitSolutions(const JointCandidates c[kRobotDof], const Branch& b, IkSolutions& out) const {
  int idx[kRobotDof] = {0, 0, 0, 0, 0, 0};
  while (true) {
    IkSolution s;
    for (int j = 0; j < kRobotDof; ++j) s.q[j] = c[j].v[idx[j]];
    s.branch = b;
    out.push(s);
    int j = kRobotDof - 1;
    while (j >= 0 && ++idx[j] == c[j].n) idx[j--] = 0;
    if (j < 0) break;
  }
}

SphericalWristIk::Posture SphericalWristIk::posture(const Joints& q) const {
  const auto& r = chain_.standardRows();
  Posture p;
  for (int j = 0; j < kRobotDof; ++j) p.theta[j] = chain_.theta(j, q[j]);
  Transform t03 = Transform::Identity();
  for (int j = 0; j < 3; ++j) t03 = t03 * DhChain::link(p.theta[j], r[j].d_mm, r[j].a_mm, r[j].alpha_rad);
  p.wrist_centre = t03 * Vector3(0.0, 0.0, d4_);
  return p;
}

Branch SphericalWristIk::classify(const Joints& q) const {
  const Posture p = posture(q);
  const Vector3& w = p.wrist_centre;
  // The wrist centre after joint 1's rotation: x is rho, the signed reach.
  const double rho = std::cos(p.theta[0]) * w.x() + std::sin(p.theta[0]) * w.y();
  const double px = rho - a1_, py = s1_ * (w.z() - d1_);
  const double ex = a2_ * std::cos(p.theta[1]), ey = a2_ * std::sin(p.theta[1]);
  return Branch{rho < 0.0, !(s1_ * px * (px * ey - py * ex) > 0.0), std::sin(p.theta[4]) < 0.0};
}

double SphericalWristIk::singularityDistance(const Joints& q) const {
  const Posture p = posture(q);
  const double axis1_m = std::hypot(p.wrist_centre.x(), p.wrist_centre.y()) / 1000.0;
  const double elbow = std::abs(std::sin(p.theta[2] + std::atan2(-s3_ * d4_, a3_)));
  return std::min({axis1_m, elbow, std::abs(std::sin(p.theta[4]))});
}

IkResult SphericalWristIk::solveNearest(const Transform& robot_T_flange, const Joints& current) const {
  IkSolutions all;
  IkResult result;
  result.status = solveDh(robot_T_flange, &current, all, true);
  double best = std::numeric_limits<double>::infinity();
  for (const IkSolution& s : all) {
    const double dist = (s.q - current).squaredNorm();
    if (dist < best) {
      best = dist;
      result.q = s.q;
      result.branch = s.branch;
    }
  }
  if (!result.ok()) result.message = failureMessage(robot_T_flange, result.status, all);
  return result;
}

IkResult SphericalWristIk::solveBranch(const Transform& robot_T_flange, const Branch& branch,
                                       const Joints& reference) const {
  IkSolutions all;
  IkResult result;
  result.status = solveDh(robot_T_flange, &reference, all);
  double best = std::numeric_limits<double>::infinity();
  bool found = false;
  for (const IkSolution& s : all) {
    const double dist = (s.q - reference).squaredNorm();
    if (s.branch == branch && dist < best) {
      best = dist;
      result.q = s.q;
      result.branch = s.branch;
      found = true;
    }
  }
  if (result.ok() && !found) {
    result.status = IkStatus::OutOfLimits;
    result.message = "the requested branch has no solution within the joint limits";
  } else if (!result.ok()) {
    result.message = failureMessage(robot_T_flange, result.status, all);
  }
  return result;
}

std::string SphericalWristIk::failureMessage(const Transform& robot_T_flange, IkStatus status,
                                             const IkSolutions& all) const {
  std::ostringstream os;
  if (status == IkStatus::InvalidInput) {
    os << "invalid pose: non-finite values or a rotation that is not orthonormal";
    return os.str();
  }
  if (status == IkStatus::OutOfLimits && all.blocked_joint >= 0) {
    const JointLimits& l = chain_.limits(all.blocked_joint);
    os << "pose needs joint " << all.blocked_joint + 1 << " = " << rad2deg(all.blocked_value_rad)
       << " deg, outside its limits [" << rad2deg(l.min_rad) << ", " << rad2deg(l.max_rad) << "] deg";
    return os.str();
  }
  const Transform t = base_inv_ * robot_T_flange;
  const Vector3 w = t.translation() - d6_ * (t.linear() * (r_alpha6_t_ * Vector3::UnitZ()));
  os << "flange at (" << robot_T_flange.translation().transpose() << ") mm: wrist centre (" << w.transpose()
     << ") mm; the arm reaches " << reach_min_ << ".." << reach_max_ << " mm from the shoulder";
  return os.str();
}

}  // namespace aramis::kinematics
