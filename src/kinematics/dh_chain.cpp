#include "aramis/kinematics/dh_chain.hpp"

#include <cmath>
#include <sstream>

namespace aramis::kinematics {

namespace {

// Modified (Craig) rows carry the a, alpha of the previous link. Shifting them by
// one row gives the standard form; the first row's a_0, alpha_0 become a fixed
// base transform, and the last link has a = alpha = 0 in both conventions.
std::array<DhRow, kRobotDof> toStandard(const std::array<DhRow, kRobotDof>& modified, Transform& base) {
  std::array<DhRow, kRobotDof> standard = modified;
  base = makeTransform(rotX(modified[0].alpha_rad), Vector3(modified[0].a_mm, 0.0, 0.0));
  for (int i = 0; i < kRobotDof; ++i) {
    const bool last = i + 1 == kRobotDof;
    standard[i].a_mm = last ? 0.0 : modified[i + 1].a_mm;
    standard[i].alpha_rad = last ? 0.0 : modified[i + 1].alpha_rad;
  }
  return standard;
}

}  // namespace

DhChain::DhChain(DhConvention convention, const std::array<DhRow, kRobotDof>& rows) {
  rows_ = convention == DhConvention::Standard ? rows : toStandard(rows, base_);
}

Transform DhChain::link(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Transform t = Transform::Identity();
  auto& m = t.matrix();
  m << ct, -st * ca, st * sa, a * ct,  //
      st, ct * ca, -ct * sa, a * st,   //
      0.0, sa, ca, d,                  //
      0.0, 0.0, 0.0, 1.0;
  return t;
}

Transform DhChain::forward(const Joints& q) const {
  Transform t = base_;
  for (int i = 0; i < kRobotDof; ++i) {
    const DhRow& r = rows_[i];
    t = t * link(theta(i, q[i]), r.d_mm, r.a_mm, r.alpha_rad);
  }
  return t;
}

std::array<Transform, kRobotDof + 1> DhChain::linkFrames(const Joints& q) const {
  std::array<Transform, kRobotDof + 1> frames;
  frames[0] = base_;
  for (int i = 0; i < kRobotDof; ++i) {
    const DhRow& r = rows_[i];
    frames[i + 1] = frames[i] * link(theta(i, q[i]), r.d_mm, r.a_mm, r.alpha_rad);
  }
  return frames;
}

bool DhChain::withinLimits(const Joints& q, double tolerance) const {
  for (int i = 0; i < kRobotDof; ++i) {
    if (!rows_[i].limits.contains(q[i], tolerance)) return false;
  }
  return true;
}

std::string DhChain::limitViolation(const Joints& q) const {
  for (int i = 0; i < kRobotDof; ++i) {
    const JointLimits& l = rows_[i].limits;
    if (!std::isfinite(q[i]) || !l.contains(q[i])) {
      std::ostringstream os;
      os << "joint " << i + 1 << " = " << rad2deg(q[i]) << " deg outside [" << rad2deg(l.min_rad) << ", "
         << rad2deg(l.max_rad) << "] deg";
      return os.str();
    }
  }
  return {};
}

}  // namespace aramis::kinematics
