#pragma once
// The path along which the fluid is stirred (thesis 5.7.4, 5.8): the learned 2D spline sampled in grid
// coordinates with the time of each sample (the learned speed profile). Arc length is measured along the
// polyline of the samples.
#include <Eigen/Core>
#include <vector>

namespace aramis::fluid {

using Vec2 = Eigen::Vector2d;

struct PathSample {
  double t_s = 0.0;
  Vec2 xy = Vec2::Zero();  // grid coordinates (cells)
};

class StirringPath {
 public:
  // At least two samples, strictly increasing times, finite coordinates; throws std::invalid_argument.
  explicit StirringPath(std::vector<PathSample> samples);

  double startTime() const { return samples_.front().t_s; }
  double endTime() const { return samples_.back().t_s; }
  const Vec2& start() const { return samples_.front().xy; }
  const Vec2& end() const { return samples_.back().xy; }
  double length() const { return arc_.back(); }
  const std::vector<PathSample>& samples() const { return samples_; }

  // Arc length reached at time t (clamped to the path's time span).
  double arcAtTime(double t_s) const;
  // Speed (cells / s) of the path at time t; 0 outside its span.
  double speedAtTime(double t_s) const;
  Vec2 pointAtArc(double s) const;    // clamped to [0, length]
  Vec2 tangentAtArc(double s) const;  // unit direction of the segment holding s
  // Arc length of the point of the path nearest to p among the points with arc length in [lo, hi] (a window,
  // so that a self-crossing path is followed along, not jumped across).
  double nearestArcWithin(const Vec2& p, double lo, double hi) const;

 private:
  std::size_t segmentAtArc(double s) const;
  std::size_t segmentAtTime(double t_s) const;
  std::vector<PathSample> samples_;
  std::vector<double> arc_;
};

}  // namespace aramis::fluid
