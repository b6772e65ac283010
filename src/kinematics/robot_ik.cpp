#include "aramis/kinematics/robot_ik.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace aramis::kin {

namespace {

constexpr double kSingular = 1e-10;  // below this |sin| a branch pair degenerates

bool isRightAngle(double alpha) { return std::abs(std::abs(alpha) - kPi / 2.0) < 1e-9; }

void require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("closed-form IK needs a spherical-wrist arm: " + what);
}

Matrix3 dhRotation(double theta, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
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
  require(isRightAngle(r[0].alpha_rad), "alpha_1 must be +-90 deg");
  require(std::abs(r[1].alpha_rad) < 1e-9, "alpha_2 must be 0 (parallel shoulder and elbow axes)");
  require(isRightAngle(r[2].alpha_rad), "alpha_3 must be +-90 deg");
  require(isRightAngle(r[3].alpha_rad), "alpha_4 must be +-90 deg");
  require(isRightAngle(r[4].alpha_rad), "alpha_5 must be +-90 deg");
  require(r[3].a_mm == 0.0 && r[4].a_mm == 0.0 && r[4].d_mm == 0.0 && r[5].a_mm == 0.0,
          "a_4, a_5, d_5 and a_6 must be 0 (axes 4-6 meet in one point)");
  require(r[1].a_mm > 0.0, "a_2 (upper arm) must be positive");
  for (const DhRow& row : r) require(row.sign == 1.0 || row.sign == -1.0, "joint sign must be +1 or -1");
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
  const double forearm = std::hypot(a3_, d4_);
  reach_min_ = std::abs(a2_ - forearm);
  reach_max_ = a2_ + forearm;
}

IkStatus SphericalWristIk::solveAll(const Transform& robot_T_flange, IkSolutions& out) const {
  return solveDh(robot_T_flange, nullptr, out);
}

IkStatus SphericalWristIk::solveDh(const Transform& robot_T_flange, const Joints* reference,
                                   IkSolutions& out) const {
  out.clear();
  if (!robot_T_flange.translation().allFinite() || !validRotation(robot_T_flange.linear()))
    return IkStatus::InvalidInput;
  const Transform t = base_inv_ * robot_T_flange;
  const Vector3 z5 = t.linear() * (r_alpha6_t_ * Vector3::UnitZ());
  const Vector3 w = t.translation() - d6_ * z5;  // wrist centre
  const double rho2 = w.x() * w.x() + w.y() * w.y() - lateral_ * lateral_;
  if (rho2 < -1e-9) return IkStatus::Unreachable;
  const double rho_abs = std::sqrt(std::max(rho2, 0.0));
  const double forearm = std::hypot(a3_, d4_);
  const double phi_v = std::atan2(-s3_ * d4_, a3_);
  bool any_geometric = false;
  for (int sh = 0; sh < 2; ++sh) {
    const double rho = sh == 0 ? rho_abs : -rho_abs;
    double theta1 = std::atan2(w.y(), w.x()) - std::atan2(-s1_ * lateral_, rho);
    if (rho_abs < kSingular && std::abs(lateral_) < kSingular) {
      // Wrist centre on axis 1: theta_1 is free; keep the current one.
      theta1 = reference ? chain_.theta(0, (*reference)[0]) : 0.0;
      if (sh == 1) theta1 += kPi;
    }
    const double px = rho - a1_;
    const double py = s1_ * (w.z() - d1_);
    const double cos_e = (px * px + py * py - a2_ * a2_ - forearm * forearm) / (2.0 * a2_ * forearm);
    if (std::abs(cos_e) > 1.0 + 1e-12) continue;
    any_geometric = true;
    const double c = std::clamp(cos_e, -1.0, 1.0);
    const double s_abs = std::sqrt(std::max(0.0, 1.0 - c * c));
    for (int el = 0; el < 2; ++el) {
      const double e = std::atan2(el == 0 ? s_abs : -s_abs, c);  // theta_3 + phi_v
      const double theta3 = e - phi_v;
      const double bx = a2_ + forearm * std::cos(e), by = forearm * std::sin(e);
      const double theta2 = std::atan2(py, px) - std::atan2(by, bx);
      const double ex = a2_ * std::cos(theta2), ey = a2_ * std::sin(theta2);
      const bool elbow_down = !(s1_ * px * (px * ey - py * ex) > 0.0);
      const double t123[3] = {theta1, theta2, theta3};
      wristSolutions(t, t123, sh == 1, elbow_down, reference, out);
      if (s_abs < kSingular) break;  // stretched or folded: both elbows coincide
    }
  }
  if (!any_geometric) return IkStatus::Unreachable;
  return out.empty() ? IkStatus::OutOfLimits : IkStatus::Ok;
}

void SphericalWristIk::wristSolutions(const Transform& base_T_flange, const double theta123[3],
                                      bool shoulder_back, bool elbow_down, const Joints* reference,
                                      IkSolutions& out) const {
  const auto& r = chain_.standardRows();
  const Matrix3 r03 = dhRotation(theta123[0], r[0].alpha_rad) * dhRotation(theta123[1], r[1].alpha_rad) *
                      dhRotation(theta123[2], r[2].alpha_rad);
  const Matrix3 m = r03.transpose() * base_T_flange.linear() * r_alpha6_t_;
  const double sin5_abs = std::hypot(m(0, 2), m(1, 2));
  const double cos5 = -s4_ * s5_ * m(2, 2);
  for (int wf = 0; wf < 2; ++wf) {
    const double sigma = wf == 0 ? 1.0 : -1.0;
    double theta4 = 0.0;
    if (sin5_abs < kSingular) {
      // Axes 4 and 6 aligned: only theta_4 + theta_6 is determined; keep theta_4.
      theta4 = reference ? chain_.theta(3, (*reference)[3]) : 0.0;
    } else {
      theta4 = std::atan2(sigma * s5_ * m(1, 2), sigma * s5_ * m(0, 2));
    }
    const double theta5 = std::atan2(sigma * sin5_abs, cos5);
    const Matrix3 r45 = dhRotation(theta4, r[3].alpha_rad) * dhRotation(theta5, r[4].alpha_rad);
    const Matrix3 n = r45.transpose() * m;
    const double theta6 = std::atan2(n(1, 0), n(0, 0));
    const double theta[6] = {theta123[0], theta123[1], theta123[2], theta4, theta5, theta6};
    emitWithEquivalents(theta, Branch{shoulder_back, elbow_down, wf == 1}, out);
    if (sin5_abs < kSingular) break;
  }
}

void SphericalWristIk::emitWithEquivalents(const double theta[6], const Branch& b, IkSolutions& out) const {
  // Candidate controller values per joint: the wrapped value and its 2pi shifts.
  double values[kRobotDof][3];
  int counts[kRobotDof];
  for (int j = 0; j < kRobotDof; ++j) {
    const double base = wrapAngle(chain_.jointFromTheta(j, theta[j]));
    counts[j] = 0;
    for (int k = -1; k <= 1; ++k) {
      const double q = base + 2.0 * kPi * k;
      if (chain_.limits(j).contains(q, 1e-9)) values[j][counts[j]++] = q;
    }
    if (counts[j] == 0) {
      out.blocked_joint = j;
      out.blocked_value_rad = base;
      return;
    }
  }
  int idx[kRobotDof] = {0, 0, 0, 0, 0, 0};
  while (true) {
    IkSolution s;
    for (int j = 0; j < kRobotDof; ++j) s.q[j] = values[j][idx[j]];
    s.branch = b;
    out.push(s);
    int j = kRobotDof - 1;
    while (j >= 0 && ++idx[j] == counts[j]) idx[j--] = 0;
    if (j < 0) break;
  }
}

Branch SphericalWristIk::classify(const Joints& q) const {
  const auto& r = chain_.standardRows();
  double theta[kRobotDof];
  for (int j = 0; j < kRobotDof; ++j) theta[j] = chain_.theta(j, q[j]);
  // Wrist centre expressed after joint 1's rotation: x is rho, the signed reach.
  const Transform t03 = DhChain::link(theta[0], r[0].d_mm, r[0].a_mm, r[0].alpha_rad) *
                        DhChain::link(theta[1], r[1].d_mm, r[1].a_mm, r[1].alpha_rad) *
                        DhChain::link(theta[2], r[2].d_mm, r[2].a_mm, r[2].alpha_rad);
  const Vector3 w = t03 * Vector3(0.0, 0.0, d4_);
  const double rho = std::cos(theta[0]) * w.x() + std::sin(theta[0]) * w.y();
  const double px = rho - a1_, py = s1_ * (w.z() - d1_);
  const double ex = a2_ * std::cos(theta[1]), ey = a2_ * std::sin(theta[1]);
  return Branch{rho < 0.0, !(s1_ * px * (px * ey - py * ex) > 0.0), std::sin(theta[4]) < 0.0};
}

double SphericalWristIk::singularityDistance(const Joints& q) const {
  const auto& r = chain_.standardRows();
  double theta[kRobotDof];
  for (int j = 0; j < kRobotDof; ++j) theta[j] = chain_.theta(j, q[j]);
  const Transform t03 = DhChain::link(theta[0], r[0].d_mm, r[0].a_mm, r[0].alpha_rad) *
                        DhChain::link(theta[1], r[1].d_mm, r[1].a_mm, r[1].alpha_rad) *
                        DhChain::link(theta[2], r[2].d_mm, r[2].a_mm, r[2].alpha_rad);
  const Vector3 w = t03 * Vector3(0.0, 0.0, d4_);
  const double axis1_m = std::hypot(w.x(), w.y()) / 1000.0;
  const double elbow = std::abs(std::sin(theta[2] + std::atan2(-s3_ * d4_, a3_)));
  return std::min({axis1_m, elbow, std::abs(std::sin(theta[4]))});
}

IkResult SphericalWristIk::solveNearest(const Transform& robot_T_flange, const Joints& current) const {
  IkSolutions all;
  IkResult result;
  result.status = solveDh(robot_T_flange, &current, all);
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
  os << "flange at (" << robot_T_flange.translation().transpose() << ") mm: wrist centre ("
     << w.transpose() << ") mm; the arm reaches " << reach_min_ << ".." << reach_max_
     << " mm from the shoulder";
  return os.str();
}

}  // namespace aramis::kin
