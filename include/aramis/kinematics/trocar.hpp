#pragma once
// Trocar (port) kinematics of thesis 3.3.4 with the excentricity compensation of
// 3.3.6: from a desired pose of the virtual-instrument frame V and a port P to
// the instrument joints (alpha_M, beta_M, gamma_M) and the flange pose.
//
// Instrument model (docs/kinematics.md), in the instrument frame I at the flange
// (z_I = shaft axis x_M; I = F * E, E the excentricity tilt):
//   I_T_V = Rz(roll) * Tz(l) * W0 * Rz(pitch) * Tx(w) * Ry(yaw),  W0 = [e_z e_x e_y]
// i.e. the shaft of length l ends in the wrist joint L, the wrist (pitch about
// z_M, perpendicular to the shaft) carries a link of length w to V, and the jaws
// turn (yaw) about y_V. x_V points along the closed jaws (thesis fig. 3.10).
#include <array>
#include <cstdint>
#include <string>

#include "aramis/kinematics/dh_chain.hpp"

namespace aramis::kinematics {

struct InstrumentGeometry {
  double shaft_length_mm = 430.0;  // l: flange to wrist joint L
  double wrist_length_mm = 9.0;    // w: wrist joint L to tip frame V
  JointLimits yaw, pitch, roll;
  double min_insertion_mm = 5.0;  // L at least this far beyond the port
  double min_outside_mm = 20.0;   // flange at least this far outside the port
  bool has_wrist = true;
};

// Thesis 3.3.6, fig. 3.18: the shaft deviates from z_F by dx, dy at its tip.
struct Excentricity {
  double dx_mm = 0.0;
  double dy_mm = 0.0;
  // F_T_I: rotation about x by asin(dx/l), then about y by asin(dy/l).
  Matrix3 tilt(double shaft_length_mm) const;
};

struct InstrumentJoints {
  double yaw_rad = 0.0;    // alpha_M
  double pitch_rad = 0.0;  // beta_M
  double roll_rad = 0.0;   // gamma_M (instrument share of the shaft roll)
};

enum class TrocarStatus : std::uint8_t {
  Ok,
  PortSingular,
  InsertionTooShallow,
  InsertionTooDeep,
  OutOfLimits,
  InvalidInput
};

struct TrocarSolution {
  TrocarStatus status = TrocarStatus::InvalidInput;
  InstrumentJoints joints;
  Transform basis_T_flange = Transform::Identity();
  Vector3 wrist_point_mm = Vector3::Zero();  // L
  double insertion_mm = 0.0;                 // |L - P|
  double view_error_rad = 0.0;               // wrist-less instruments: x_V off the shaft
  std::string message;
  bool ok() const { return status == TrocarStatus::Ok; }
};

// How the roll about the shaft is shared: the flange's roll reference follows
// the thesis (Z-Y-Z Euler angles of the shaft axis with gamma_F = 0) and the
// instrument roll joint turns the rest; with robot_roll the robot's last axis
// turns it all and the instrument roll stays 0 (gamma_M = gamma'_M + gamma_F).
class TrocarKinematics {
 public:
  TrocarKinematics(const InstrumentGeometry& geometry, const Vector3& port_mm, const Excentricity& excentricity = {},
                   bool robot_roll = false);

  // basis_T_tip: desired pose of V in the basis frame. The yaw branch (two
  // solutions differ by the sign of the pitch axis) nearest to `hint` is chosen.
  TrocarSolution solve(const Transform& basis_T_tip, const InstrumentJoints& hint = {}) const;
  // Forward model: the tip pose for a flange pose and instrument joints.
  Transform tipPose(const Transform& basis_T_flange, const InstrumentJoints& joints) const;
  // Frames along the instrument for views and collision boxes: instrument base I
  // (on the flange), wrist joint L (shaft end, x along the wrist link) and tip V.
  std::array<Transform, 3> instrumentFrames(const Transform& basis_T_flange, const InstrumentJoints& joints) const;

  const Vector3& port() const { return port_; }
  const InstrumentGeometry& geometry() const { return geometry_; }

 private:
  bool solveBranch(const Transform& tip, double sign, TrocarSolution& out) const;
  TrocarStatus classify(const TrocarSolution& s) const;
  std::string describe(const TrocarSolution& s) const;

  InstrumentGeometry geometry_;
  Vector3 port_;
  Matrix3 tilt_;  // F_R_I
  bool robot_roll_;
};

const char* toString(TrocarStatus s);

// Thesis 3.3.5: gauge forces (frame G on the shaft, parallel to the instrument
// frame after its roll) into the basis frame, then into the PHANToM frame.
Vector3 gaugeToBasis(const Matrix3& basis_R_gauge, const Vector3& force_gauge_n);
Vector3 basisToPhantom(const Matrix3& basis_R_phantom, const Vector3& force_basis_n);

}  // namespace aramis::kinematics
