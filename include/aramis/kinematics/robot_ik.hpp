#pragma once
// Closed-form inverse kinematics of six-joint arms with a spherical wrist
// (thesis A.3 for the Kuka KR6/2, A.4 for the MELFA 6SL).
//
// The solver accepts any standard-form DH chain of this family: alpha_1 = +-90,
// alpha_2 = 0 (shoulder and elbow axes parallel), alpha_3, alpha_4, alpha_5 = +-90,
// a_4 = a_5 = d_5 = a_6 = 0 (the last three axes meet in the wrist centre). Both
// robots of the thesis belong to it, so one derivation serves both (docs/kinematics.md).
//
// Every pose has up to eight geometric branches (shoulder front/back, elbow
// up/down, wrist flip/no flip); joints with a range wider than 360 degrees add
// their 2*pi equivalents. solveAll returns every branch within the joint limits.
#include <cmath>
#include <cstdint>
#include <string>

#include "aramis/kinematics/dh_chain.hpp"

namespace aramis::kinematics {

struct Branch {
  bool shoulder_back = false;  // wrist centre behind joint 1 (column turned 180 deg)
  bool elbow_down = false;
  bool wrist_flip = false;  // sin(theta_5) < 0
  bool operator==(const Branch&) const = default;
};

enum class IkStatus : std::uint8_t {
  Ok,
  Unreachable,   // the wrist centre is out of the arm's reach
  OutOfLimits,   // geometric solutions exist, none within the joint limits
  InvalidInput,  // non-finite or non-orthonormal pose
};

struct IkSolution {
  Joints q;
  Branch branch;
};

// Fixed capacity: 8 branches x 2pi-equivalents of joints 1, 4 and 6; no allocation.
class IkSolutions {
 public:
  static constexpr int kCapacity = 64;
  int size() const { return count_; }
  bool empty() const { return count_ == 0; }
  const IkSolution& operator[](int i) const { return items_[i]; }
  void push(const IkSolution& s) {
    if (count_ < kCapacity) items_[count_++] = s;
  }
  void clear() {
    count_ = 0;
    blocked_joint = -1;
  }
  // Diagnostics when geometric solutions were dropped by a joint limit.
  int blocked_joint = -1;  // 0-based
  double blocked_value_rad = 0.0;
  const IkSolution* begin() const { return items_; }
  const IkSolution* end() const { return items_ + count_; }

 private:
  IkSolution items_[kCapacity];
  int count_ = 0;
};

struct IkResult {
  IkStatus status = IkStatus::InvalidInput;
  Joints q = Joints::Zero();
  Branch branch;
  std::string message;  // filled when status != Ok
  bool ok() const { return status == IkStatus::Ok; }
};

const char* toString(IkStatus s);

// An angle kept as its cosine and sine: the IK composes angles algebraically
// and calls atan2 only for the joint values it returns.
struct Angle {
  double c = 1.0, s = 0.0;
  static Angle of(double rad) { return {std::cos(rad), std::sin(rad)}; }
  // The angle from direction (ax, ay) to direction (bx, by).
  static Angle between(double ax, double ay, double bx, double by) {
    const double n = std::sqrt((ax * ax + ay * ay) * (bx * bx + by * by));
    return {(ax * bx + ay * by) / n, (ax * by - ay * bx) / n};
  }
  Angle plus(const Angle& o) const { return {c * o.c - s * o.s, s * o.c + c * o.s}; }
  Angle minus(const Angle& o) const { return {c * o.c + s * o.s, s * o.c - c * o.s}; }
  double rad() const { return std::atan2(s, c); }
};

class SphericalWristIk {
 public:
  // Throws std::invalid_argument naming the violated condition when the chain is
  // not of the supported family.
  explicit SphericalWristIk(const DhChain& chain);

  // Every solution within the joint limits. status tells why the list is empty.
  IkStatus solveAll(const Transform& robot_T_flange, IkSolutions& out) const;
  // The solution nearest to `current` in joint space (continuity of posture). The
  // caller bounds the step (joint speed limits): near a singularity two branches
  // meet, and a jump that a limit forces is refused there, not here.
  IkResult solveNearest(const Transform& robot_T_flange, const Joints& current) const;
  // The solution of a given branch nearest to `reference` (e.g. the A.3 choice).
  IkResult solveBranch(const Transform& robot_T_flange, const Branch& branch, const Joints& reference) const;

  // The geometric branch a posture belongs to, and how far it is from the
  // nearest singularity (min of |sin| of the elbow and wrist angles and the
  // wrist centre's distance from axis 1 in metres).
  Branch classify(const Joints& q) const;
  double singularityDistance(const Joints& q) const;

  const DhChain& chain() const { return chain_; }

 private:
  IkStatus solveDh(const Transform& robot_T_flange, const Joints* reference, IkSolutions& out,
                   bool nearest_only = false) const;
  // DH angles of a posture and its wrist centre (base of the standard chain).
  struct Posture {
    double theta[kRobotDof];
    Vector3 wrist_centre;
  };
  Posture posture(const Joints& q) const;
  struct JointCandidates {
    double v[3];
    int n = 0;
  };
  // Joints 1-3 of one shoulder/elbow branch and their in-limit values.
  struct ArmSolution {
    Angle theta[3];
    JointCandidates cand[3];
    Branch branch;
  };
  void wristSolutions(const Transform& base_T_flange, const ArmSolution& arm, const Joints* reference,
                      IkSolutions& out) const;
  void wristNearest(const Transform& t, ArmSolution* arms, int count, const Joints& reference, IkSolutions& out) const;
  bool candidates(int joint, double theta, JointCandidates& c, IkSolutions& out) const;
  void emitSolutions(const JointCandidates c[kRobotDof], const Branch& b, IkSolutions& out) const;
  std::string failureMessage(const Transform& robot_T_flange, IkStatus status, const IkSolutions& all) const;

  DhChain chain_;
  Transform base_inv_;
  double s1_, s3_, s4_, s5_;  // sin(alpha_i) = +-1
  double d1_, a1_, a2_, a3_, d4_, d6_, lateral_;
  Matrix3 r_alpha6_t_;  // Rx(alpha_6)^T
  Angle alpha_[kRobotDof];
  Angle phi_v_;  // direction of the forearm (a3, -sin(alpha3) d4) in the arm plane
  double forearm_ = 0.0;
  double reach_min_ = 0.0, reach_max_ = 0.0;
};

}  // namespace aramis::kinematics
