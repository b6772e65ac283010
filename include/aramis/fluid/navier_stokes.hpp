#pragma once
// 2D incompressible Navier-Stokes (thesis eq. 5.23-5.25) on a staggered (MAC) grid in the manner of NaSt2D
// (Griebel, Dornseifer, Neunhoeffer): explicit tentative velocities F, G with donor-cell mixing of the
// convective terms, a pressure Poisson equation solved directly (pressure_poisson.hpp), the velocity correction
// u = F - dt dp/dx, v = G - dt dp/dy, and the adaptive time step of the stability conditions.
// docs/fluid.md has the equations and boundary conditions.
//
// Grid units: cell length h = 1, the interior spans [0, imax] x [0, jmax]; time in seconds; the viscosity
// is 1 / reynolds (cells^2 / s). Arrays carry one ghost layer: cell (i, j), 1 <= i <= imax, 1 <= j <= jmax,
// is FlagGrid cell (i - 1, j - 1). u(i, j) lives on the face between cells (i, j) and (i + 1, j), at
// (x, y) = (i, j - 0.5); v(i, j) on the face between (i, j) and (i, j + 1), at (i - 0.5, j).
//
// No-slip everywhere: the normal velocity is 0 on every face between fluid and obstacle (or wall), and
// the tangential velocity of a face between two obstacle cells mirrors the fluid face next to it so that
// it vanishes on the wall. Forcing (the stirring) and a mass source field (the outflow sink) enter
// through addForcing() and setMassSource().
#include <cstdint>
#include <memory>
#include <vector>

#include "aramis/fluid/flag_grid.hpp"

namespace aramis::fluid {

class PressurePoisson;

struct FluidParams {
  double reynolds = 5.0;  // 1 / viscosity in grid units: low, so that no small vortices form (5.8)
  double tau = 0.5;       // safety factor of the time-step conditions
  double dt_max = 0.05;   // s
  double gamma = 0.9;     // donor-cell mixing of the convective terms (0 central, 1 upwind)
};

struct StepReport {
  double dt = 0.0;
};

class NavierStokes2D {
 public:
  NavierStokes2D(const FlagGrid& flags, const FluidParams& params);
  ~NavierStokes2D();
  NavierStokes2D(const NavierStokes2D&) = delete;
  NavierStokes2D& operator=(const NavierStokes2D&) = delete;

  int imax() const { return imax_; }
  int jmax() const { return jmax_; }
  bool fluid(int i, int j) const { return fluid_[idx(i, j)] != 0; }
  bool uFace(int i, int j) const { return fluid(i, j) && fluid(i + 1, j); }  // u(i, j) between fluid cells
  bool vFace(int i, int j) const { return fluid(i, j) && fluid(i, j + 1); }
  double u(int i, int j) const { return u_[idx(i, j)]; }
  double v(int i, int j) const { return v_[idx(i, j)]; }
  double p(int i, int j) const { return p_[idx(i, j)]; }
  const std::vector<double>& uField() const { return u_; }
  const std::vector<double>& vField() const { return v_; }
  double time() const { return time_; }
  int fluidCellCount() const { return fluid_cells_; }

  // The step length the stability conditions allow now (eq. of NaSt2D: diffusion and CFL).
  double stableTimeStep() const;
  // Relaxation of the tentative velocities towards a target, applied in the next step (cleared after it):
  // F <- F + weight * (target - F) on the face, weight in [0, 1] (accumulated weights are capped at 1).
  void addUForcing(int i, int j, double weight, double target);
  void addVForcing(int i, int j, double weight, double target);
  // Mass source per cell (1/s; div u = source): the outflow sink and its compensation. Must sum to 0 over
  // the fluid cells for the Neumann problem to be solvable.
  void setMassSource(std::vector<double> source);
  // One time step of length dt (use stableTimeStep() or less).
  StepReport step(double dt);

  // Discrete divergence of cell (i, j) minus its mass source, for tests.
  double divergenceDefect(int i, int j) const;
  std::size_t idx(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(imax_ + 2) + static_cast<std::size_t>(i);
  }

 private:
  void applyVelocityBoundary();
  void tentativeVelocities(double dt);
  void applyForcing();
  void solvePressure(double dt);
  void correctVelocities(double dt);

  int imax_, jmax_;
  FluidParams params_;
  std::vector<std::uint8_t> fluid_;
  int fluid_cells_ = 0;
  std::vector<double> u_, v_, f_, g_, p_, rhs_, source_;
  std::vector<double> fu_weight_, fu_target_, fv_weight_, fv_target_;
  std::unique_ptr<PressurePoisson> pressure_;  // factored once: the obstacles do not change
  double time_ = 0.0;
};

}  // namespace aramis::fluid
