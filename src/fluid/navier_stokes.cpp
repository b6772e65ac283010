#include "aramis/fluid/navier_stokes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "aramis/fluid/pressure_poisson.hpp"

namespace aramis::fluid {

NavierStokes2D::NavierStokes2D(const FlagGrid& flags, const FluidParams& params)
    : imax_(flags.width()), jmax_(flags.height()), params_(params) {
  if (imax_ < 2 || jmax_ < 2) throw std::invalid_argument("fluid grid needs at least 2 x 2 cells");
  const std::size_t n = idx(imax_ + 1, jmax_ + 1) + 1;
  fluid_.assign(n, 0);
  for (int j = 1; j <= jmax_; ++j)
    for (int i = 1; i <= imax_; ++i) {
      const bool f = !flags.obstacle(i - 1, j - 1);
      fluid_[idx(i, j)] = f ? 1 : 0;
      fluid_cells_ += f ? 1 : 0;
    }
  u_.assign(n, 0.0);
  v_.assign(n, 0.0);
  f_.assign(n, 0.0);
  g_.assign(n, 0.0);
  p_.assign(n, 0.0);
  rhs_.assign(n, 0.0);
  source_.assign(n, 0.0);
  fu_weight_.assign(n, 0.0);
  fu_target_.assign(n, 0.0);
  fv_weight_.assign(n, 0.0);
  fv_target_.assign(n, 0.0);
  pressure_ = std::make_unique<PressurePoisson>(fluid_, imax_, jmax_);
}

NavierStokes2D::~NavierStokes2D() = default;

double NavierStokes2D::stableTimeStep() const {
  double umax = 0.0, vmax = 0.0;
  for (std::size_t k = 0; k < u_.size(); ++k) {
    umax = std::max(umax, std::abs(u_[k]));
    vmax = std::max(vmax, std::abs(v_[k]));
  }
  // Targets of the forcing count as velocities: they appear in the next step.
  for (std::size_t k = 0; k < u_.size(); ++k) {
    if (fu_weight_[k] > 0.0) umax = std::max(umax, std::abs(fu_target_[k] / fu_weight_[k]));
    if (fv_weight_[k] > 0.0) vmax = std::max(vmax, std::abs(fv_target_[k] / fv_weight_[k]));
  }
  double dt = params_.reynolds / 2.0 / (1.0 + 1.0);  // Re/2 (1/dx^2 + 1/dy^2)^-1 with h = 1
  if (umax > 0.0) dt = std::min(dt, 1.0 / umax);
  if (vmax > 0.0) dt = std::min(dt, 1.0 / vmax);
  return std::min(params_.tau * dt, params_.dt_max);
}

void NavierStokes2D::addUForcing(int i, int j, double weight, double target) {
  if (i < 1 || i >= imax_ || j < 1 || j > jmax_ || weight <= 0.0) return;
  fu_weight_[idx(i, j)] += weight;
  fu_target_[idx(i, j)] += weight * target;
}

void NavierStokes2D::addVForcing(int i, int j, double weight, double target) {
  if (i < 1 || i > imax_ || j < 1 || j >= jmax_ || weight <= 0.0) return;
  fv_weight_[idx(i, j)] += weight;
  fv_target_[idx(i, j)] += weight * target;
}

void NavierStokes2D::setMassSource(std::vector<double> source) {
  if (source.size() != source_.size()) throw std::invalid_argument("mass source has the wrong size");
  source_ = std::move(source);
}

// Normal velocities vanish on faces touching an obstacle or the wall; a face between two obstacle cells
// mirrors the fluid face beside it (the neighbour rule leaves at most one such fluid face).
void NavierStokes2D::applyVelocityBoundary() {
  for (int j = 0; j <= jmax_ + 1; ++j)
    for (int i = 0; i <= imax_ + 1; ++i) {
      const std::size_t k = idx(i, j);
      if (i <= imax_ && !uFace(i, j)) {
        double value = 0.0;
        if (!fluid(i, j) && !fluid(i + 1, j)) {
          if (j + 1 <= jmax_ + 1 && uFace(i, j + 1))
            value = -u_[idx(i, j + 1)];
          else if (j - 1 >= 0 && uFace(i, j - 1))
            value = -u_[idx(i, j - 1)];
        }
        u_[k] = value;
      }
      if (j <= jmax_ && !vFace(i, j)) {
        double value = 0.0;
        if (!fluid(i, j) && !fluid(i, j + 1)) {
          if (i + 1 <= imax_ + 1 && vFace(i + 1, j))
            value = -v_[idx(i + 1, j)];
          else if (i - 1 >= 0 && vFace(i - 1, j))
            value = -v_[idx(i - 1, j)];
        }
        v_[k] = value;
      }
    }
}

void NavierStokes2D::tentativeVelocities(double dt) {
  const double nu = 1.0 / params_.reynolds, gm = params_.gamma;
  for (int j = 0; j <= jmax_ + 1; ++j)
    for (int i = 0; i <= imax_ + 1; ++i) {
      const std::size_t k = idx(i, j);
      f_[k] = u_[k];
      g_[k] = v_[k];
      if (i <= imax_ && j <= jmax_ + 1 && uFace(i, j)) {
        const double uc = u_[k], ue = u_[idx(i + 1, j)], uw = u_[idx(i - 1, j)];
        const double un = u_[idx(i, j + 1)], us = u_[idx(i, j - 1)];
        const double lap = ue - 2.0 * uc + uw + un - 2.0 * uc + us;
        const double du2dx = ((uc + ue) * (uc + ue) - (uw + uc) * (uw + uc)) / 4.0 +
                             gm * (std::abs(uc + ue) * (uc - ue) - std::abs(uw + uc) * (uw - uc)) / 4.0;
        const double vn = v_[k] + v_[idx(i + 1, j)];
        const double vs = v_[idx(i, j - 1)] + v_[idx(i + 1, j - 1)];
        const double duvdy =
            (vn * (uc + un) - vs * (us + uc)) / 4.0 + gm * (std::abs(vn) * (uc - un) - std::abs(vs) * (us - uc)) / 4.0;
        f_[k] = uc + dt * (nu * lap - du2dx - duvdy);
      }
      if (j <= jmax_ && vFace(i, j)) {
        const double vc = v_[k], vn = v_[idx(i, j + 1)], vs = v_[idx(i, j - 1)];
        const double ve = v_[idx(i + 1, j)], vw = v_[idx(i - 1, j)];
        const double lap = ve - 2.0 * vc + vw + vn - 2.0 * vc + vs;
        const double dv2dy = ((vc + vn) * (vc + vn) - (vs + vc) * (vs + vc)) / 4.0 +
                             gm * (std::abs(vc + vn) * (vc - vn) - std::abs(vs + vc) * (vs - vc)) / 4.0;
        const double ue = u_[k] + u_[idx(i, j + 1)];
        const double uw = u_[idx(i - 1, j)] + u_[idx(i - 1, j + 1)];
        const double duvdx =
            (ue * (vc + ve) - uw * (vw + vc)) / 4.0 + gm * (std::abs(ue) * (vc - ve) - std::abs(uw) * (vw - vc)) / 4.0;
        g_[k] = vc + dt * (nu * lap - duvdx - dv2dy);
      }
    }
}

void NavierStokes2D::applyForcing() {
  for (int j = 1; j <= jmax_; ++j)
    for (int i = 1; i <= imax_; ++i) {
      const std::size_t k = idx(i, j);
      if (fu_weight_[k] > 0.0 && uFace(i, j)) {
        const double w = std::min(1.0, fu_weight_[k]);
        f_[k] += w * (fu_target_[k] / fu_weight_[k] - f_[k]);
      }
      if (fv_weight_[k] > 0.0 && vFace(i, j)) {
        const double w = std::min(1.0, fv_weight_[k]);
        g_[k] += w * (fv_target_[k] / fv_weight_[k] - g_[k]);
      }
      fu_weight_[k] = fu_target_[k] = fv_weight_[k] = fv_target_[k] = 0.0;
    }
}

void NavierStokes2D::solvePressure(double dt) {
  for (int j = 1; j <= jmax_; ++j)
    for (int i = 1; i <= imax_; ++i) {
      const std::size_t k = idx(i, j);
      rhs_[k] = fluid(i, j) ? ((f_[k] - f_[idx(i - 1, j)] + g_[k] - g_[idx(i, j - 1)]) - source_[k]) / dt : 0.0;
    }
  pressure_->solve(rhs_, p_);
}

void NavierStokes2D::correctVelocities(double dt) {
  for (int j = 1; j <= jmax_; ++j)
    for (int i = 1; i <= imax_; ++i) {
      const std::size_t k = idx(i, j);
      if (uFace(i, j)) u_[k] = f_[k] - dt * (p_[idx(i + 1, j)] - p_[k]);
      if (vFace(i, j)) v_[k] = g_[k] - dt * (p_[idx(i, j + 1)] - p_[k]);
    }
}

StepReport NavierStokes2D::step(double dt) {
  StepReport report;
  report.dt = dt;
  applyVelocityBoundary();
  tentativeVelocities(dt);
  applyForcing();
  solvePressure(dt);
  correctVelocities(dt);
  applyVelocityBoundary();
  time_ += dt;
  return report;
}

double NavierStokes2D::divergenceDefect(int i, int j) const {
  const std::size_t k = idx(i, j);
  return u_[k] - u_[idx(i - 1, j)] + v_[k] - v_[idx(i, j - 1)] - source_[k];
}

}  // namespace aramis::fluid
