#include "aramis/fluid/particle_tracer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "aramis/fluid/navier_stokes.hpp"

namespace aramis::fluid {

// field(i, j) sits at (i + ox, j + oy) in grid coordinates; gx, gy are already shifted so that the node
// (i, j) is at integer (gx, gy) = (i, j).
double ParticleTracer::interpolate(const std::vector<double>& field, double gx, double gy, int imax_face,
                                   int jmax_face) const {
  gx = std::clamp(gx, 0.0, static_cast<double>(imax_face));
  gy = std::clamp(gy, 0.0, static_cast<double>(jmax_face));
  const int i0 = std::min(static_cast<int>(std::floor(gx)), imax_face - 1);
  const int j0 = std::min(static_cast<int>(std::floor(gy)), jmax_face - 1);
  const double fx = gx - i0, fy = gy - j0;
  const double a = field[solver_.idx(i0, j0)], b = field[solver_.idx(i0 + 1, j0)];
  const double c = field[solver_.idx(i0, j0 + 1)], d = field[solver_.idx(i0 + 1, j0 + 1)];
  return (1.0 - fy) * ((1.0 - fx) * a + fx * b) + fy * ((1.0 - fx) * c + fx * d);
}

Vec2 ParticleTracer::velocity(const std::vector<double>& u, const std::vector<double>& v, const Vec2& xy) const {
  // u(i, j) at (i, j - 0.5); v(i, j) at (i - 0.5, j).
  const double ux = interpolate(u, xy.x(), xy.y() + 0.5, solver_.imax(), solver_.jmax() + 1);
  const double vy = interpolate(v, xy.x() + 0.5, xy.y(), solver_.imax() + 1, solver_.jmax());
  return Vec2(ux, vy);
}

bool ParticleTracer::inFluid(const Vec2& xy) const {
  if (!(xy.x() >= 0.0 && xy.y() >= 0.0 && xy.x() < flags_.width() && xy.y() < flags_.height())) return false;
  return !flags_.obstacle(static_cast<int>(xy.x()), static_cast<int>(xy.y()));
}

Vec2 ParticleTracer::advance(const std::vector<double>& u0, const std::vector<double>& v0,
                             const std::vector<double>& u1, const std::vector<double>& v1, double t0, double t1,
                             Vec2 xy) const {
  const double span = t1 - t0;
  if (!(span > 0.0)) return xy;
  auto at = [&](const Vec2& p, double t) {
    const double w = std::clamp((t - t0) / span, 0.0, 1.0);
    const Vec2 a = velocity(u0, v0, p), b = velocity(u1, v1, p);
    return Vec2((1.0 - w) * a.x() + w * b.x(), (1.0 - w) * a.y() + w * b.y());
  };
  const double speed = std::max(at(xy, t0).norm(), at(xy, t1).norm());
  const int steps = std::max(1, static_cast<int>(std::ceil(speed * span / 0.25)));
  const double h = span / steps;
  for (int s = 0; s < steps; ++s) {
    const double t = t0 + s * h;
    double dt = h;
    for (int tries = 0; tries < 10; ++tries, dt *= 0.5) {
      const Vec2 k1 = at(xy, t);
      const Vec2 mid(xy.x() + 0.5 * dt * k1.x(), xy.y() + 0.5 * dt * k1.y());
      const Vec2 k2 = at(mid, t + 0.5 * dt);
      const Vec2 next(xy.x() + dt * k2.x(), xy.y() + dt * k2.y());
      if (inFluid(mid) && inFluid(next)) {
        xy = next;
        break;
      }
    }
  }
  return xy;
}

Vec2 projectIntoFluid(const FlagGrid& flags, const Vec2& xy) {
  const int ix = static_cast<int>(std::floor(xy.x())), iy = static_cast<int>(std::floor(xy.y()));
  if (!flags.obstacleOrOutside(ix, iy)) return xy;
  double best = std::numeric_limits<double>::infinity();
  Vec2 out = xy;
  for (int y = 0; y < flags.height(); ++y)
    for (int x = 0; x < flags.width(); ++x) {
      if (flags.obstacle(x, y)) continue;
      const Vec2 c(x + 0.5, y + 0.5);
      const double d = (c - xy).squaredNorm();
      if (d < best) {
        best = d;
        out = c;
      }
    }
  return out;
}

}  // namespace aramis::fluid
