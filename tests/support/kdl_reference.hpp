#pragma once
// Orocos KDL model of a DH chain: an independent reference for FK and numeric IK
// (test and benchmark only). KDL works in metres here, so its default LMA
// weights (position vs. rotation) keep their meaning.
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>

#include "aramis/kinematics/dh_chain.hpp"

namespace aramis::test {

inline KDL::Chain kdlChain(const kinematics::DhChain& chain) {
  KDL::Chain c;
  const auto& base = chain.base();
  KDL::Frame b(KDL::Rotation(base(0, 0), base(0, 1), base(0, 2), base(1, 0), base(1, 1), base(1, 2), base(2, 0),
                             base(2, 1), base(2, 2)),
               KDL::Vector(base(0, 3) / 1000.0, base(1, 3) / 1000.0, base(2, 3) / 1000.0));
  c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), b));
  for (const auto& r : chain.standardRows()) {
    // KDL applies Rz(q) at the joint, then the DH frame with the offset as theta.
    c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ, r.sign),
                              KDL::Frame::DH(r.a_mm / 1000.0, r.alpha_rad, r.d_mm / 1000.0, r.offset_rad)));
  }
  return c;
}

inline KDL::Frame toKdl(const kinematics::Transform& t) {
  return KDL::Frame(KDL::Rotation(t(0, 0), t(0, 1), t(0, 2), t(1, 0), t(1, 1), t(1, 2), t(2, 0), t(2, 1), t(2, 2)),
                    KDL::Vector(t(0, 3) / 1000.0, t(1, 3) / 1000.0, t(2, 3) / 1000.0));
}

inline kinematics::Transform fromKdl(const KDL::Frame& f) {
  kinematics::Transform t = kinematics::Transform::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t(r, c) = f.M(r, c);
    t(r, 3) = f.p(r) * 1000.0;
  }
  return t;
}

inline KDL::JntArray toKdl(const kinematics::Joints& q) {
  KDL::JntArray a(kinematics::kRobotDof);
  for (int i = 0; i < kinematics::kRobotDof; ++i) a(static_cast<unsigned>(i)) = q[i];
  return a;
}

inline kinematics::Joints fromKdl(const KDL::JntArray& a) {
  kinematics::Joints q;
  for (int i = 0; i < kinematics::kRobotDof; ++i) q[i] = a(static_cast<unsigned>(i));
  return q;
}

}  // namespace aramis::test
