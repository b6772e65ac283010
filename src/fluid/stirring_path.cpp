#include "aramis/fluid/stirring_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace aramis::fluid {

StirringPath::StirringPath(std::vector<PathSample> samples) : samples_(std::move(samples)) {
  if (samples_.size() < 2) throw std::invalid_argument("stirring path needs at least two samples");
  arc_.assign(samples_.size(), 0.0);
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    if (!std::isfinite(samples_[k].t_s) || !samples_[k].xy.allFinite())
      throw std::invalid_argument("stirring path sample " + std::to_string(k) + " is not finite");
    if (k == 0) continue;
    if (!(samples_[k].t_s > samples_[k - 1].t_s))
      throw std::invalid_argument("stirring path times must increase strictly (sample " + std::to_string(k) + ")");
    arc_[k] = arc_[k - 1] + (samples_[k].xy - samples_[k - 1].xy).norm();
  }
}

std::size_t StirringPath::segmentAtTime(double t_s) const {
  const auto it =
      std::upper_bound(samples_.begin(), samples_.end(), t_s, [](double t, const PathSample& p) { return t < p.t_s; });
  const auto k = static_cast<std::size_t>(std::distance(samples_.begin(), it));
  return std::clamp<std::size_t>(k == 0 ? 0 : k - 1, 0, samples_.size() - 2);
}

std::size_t StirringPath::segmentAtArc(double s) const {
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
  const auto k = static_cast<std::size_t>(std::distance(arc_.begin(), it));
  return std::clamp<std::size_t>(k == 0 ? 0 : k - 1, 0, arc_.size() - 2);
}

double StirringPath::arcAtTime(double t_s) const {
  if (t_s <= startTime()) return 0.0;
  if (t_s >= endTime()) return length();
  const std::size_t k = segmentAtTime(t_s);
  const double f = (t_s - samples_[k].t_s) / (samples_[k + 1].t_s - samples_[k].t_s);
  return arc_[k] + f * (arc_[k + 1] - arc_[k]);
}

double StirringPath::speedAtTime(double t_s) const {
  if (t_s < startTime() || t_s > endTime()) return 0.0;
  const std::size_t k = segmentAtTime(t_s);
  return (arc_[k + 1] - arc_[k]) / (samples_[k + 1].t_s - samples_[k].t_s);
}

Vec2 StirringPath::pointAtArc(double s) const {
  s = std::clamp(s, 0.0, length());
  const std::size_t k = segmentAtArc(s);
  const double span = arc_[k + 1] - arc_[k];
  const double f = span > 0.0 ? (s - arc_[k]) / span : 0.0;
  return samples_[k].xy + f * (samples_[k + 1].xy - samples_[k].xy);
}

Vec2 StirringPath::tangentAtArc(double s) const {
  std::size_t k = segmentAtArc(std::clamp(s, 0.0, length()));
  // Skip zero-length segments (a pause in the demonstration) in either direction.
  for (std::size_t m = k; m + 1 < samples_.size(); ++m) {
    const Vec2 d = samples_[m + 1].xy - samples_[m].xy;
    if (d.norm() > 0.0) return d.normalized();
  }
  for (std::size_t m = k + 1; m-- > 0;) {
    const Vec2 d = samples_[m + 1].xy - samples_[m].xy;
    if (d.norm() > 0.0) return d.normalized();
  }
  return Vec2::Zero();
}

double StirringPath::nearestArcWithin(const Vec2& p, double lo, double hi) const {
  lo = std::clamp(lo, 0.0, length());
  hi = std::clamp(hi, lo, length());
  double best_arc = lo, best = (pointAtArc(lo) - p).squaredNorm();
  for (std::size_t k = segmentAtArc(lo); k + 1 < samples_.size() && arc_[k] <= hi; ++k) {
    const double span = arc_[k + 1] - arc_[k];
    if (span <= 0.0) continue;
    const Vec2 d = samples_[k + 1].xy - samples_[k].xy;
    const double f = std::clamp((p - samples_[k].xy).dot(d) / d.squaredNorm(), 0.0, 1.0);
    const double s = std::clamp(arc_[k] + f * span, lo, hi);
    const double e = (pointAtArc(s) - p).squaredNorm();
    if (e < best) {
      best = e;
      best_arc = s;
    }
  }
  return best_arc;
}

}  // namespace aramis::fluid
