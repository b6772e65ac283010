#include "aramis/skill/events.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "aramis/io/csv.hpp"
#include "aramis/model/config_error.hpp"

namespace aramis::skill {

// An hour of demonstration: a surgical task is minutes long; a longer span is a wrong time stamp, and resampling
// it every resample_dt_s would take unbounded memory.
constexpr double kMaxDemonstrationSpanS = 3600.0;

std::size_t Signal::index(double time) const {
  if (t.empty()) return 0;
  const double k = std::round((time - t.front()) / dt);
  if (k <= 0.0) return 0;
  return std::min(static_cast<std::size_t>(k), t.size() - 1);
}

Eigen::Vector3d Signal::positionAt(double time) const { return p[index(time)]; }

std::string Event::str() const {
  std::ostringstream o;
  o << toString(type) << "@" << t;
  return o.str();
}

Signal resampleTrack(int track, const std::vector<io::TrajectorySample>& raw, const Thresholds& th) {
  Signal s;
  s.track = track;
  s.dt = th.resample_dt_s;
  if (raw.empty()) return s;
  const double t0 = raw.front().t;
  const double t1 = raw.back().t;
  if (t1 - t0 > kMaxDemonstrationSpanS)
    throw model::ConfigError("demonstration track " + std::to_string(track) + " spans " + io::formatNumber(t1 - t0) +
                             " s (t " + io::formatNumber(t0) + " .. " + io::formatNumber(t1) +
                             "); learning reads at most " + io::formatNumber(kMaxDemonstrationSpanS) +
                             " s: is a time stamp wrong?");
  const auto n = static_cast<std::size_t>(std::floor((t1 - t0) / s.dt + 1e-9)) + 1;
  const double sigma = th.tremor_sigma_s;
  const double reach = 3.0 * sigma;
  std::size_t lo = 0, step = 0;
  s.t.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double tk = t0 + static_cast<double>(k) * s.dt;
    while (lo < raw.size() && raw[lo].t < tk - reach) ++lo;
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), f = Eigen::Vector3d::Zero();
    double w = 0.0;
    for (std::size_t i = lo; i < raw.size() && raw[i].t <= tk + reach; ++i) {
      const double d = (raw[i].t - tk) / sigma;
      const double wi = std::exp(-0.5 * d * d);
      p += wi * raw[i].position;
      f += wi * raw[i].force;
      w += wi;
    }
    while (step + 1 < raw.size() && raw[step + 1].t <= tk + 1e-12) ++step;
    std::size_t nearest = step;
    if (step + 1 < raw.size() && raw[step + 1].t - tk < tk - raw[step].t) nearest = step + 1;
    if (w <= 0.0) {
      p = raw[nearest].position;
      f = raw[nearest].force;
      w = 1.0;
    }
    s.t.push_back(tk);
    s.p.emplace_back(p / w);
    s.f.emplace_back(f / w);
    s.q.push_back(raw[nearest].orientation);
    // The nearest sample: a change shows half way between the samples either side of it.
    s.grip.push_back(raw[nearest].grip > th.grip_level ? 1 : 0);
  }
  return s;
}

namespace {

// A stretch [first, last] of grid indices.
struct Stretch {
  std::size_t first = 0, last = 0;
};

// Marks every window of w + 1 samples whose points lie within `radius` of its reference
// point and merges the marked samples into stretches.
std::vector<Stretch> markedStretches(const Signal& s, std::size_t w, double radius, ClusterReference ref) {
  const std::size_t n = s.size();
  std::vector<Stretch> out;
  if (n <= w) return out;
  std::vector<char> marked(n, 0);
  for (std::size_t i = 0; i + w < n; ++i) {
    Eigen::Vector3d c = s.p[i];
    if (ref == ClusterReference::kCentroid) {
      c.setZero();
      for (std::size_t k = i; k <= i + w; ++k) c += s.p[k];
      c /= static_cast<double>(w + 1);
    }
    bool inside = true;
    for (std::size_t k = i; k <= i + w && inside; ++k) inside = (s.p[k] - c).norm() <= radius;
    if (inside)
      std::fill(marked.begin() + static_cast<std::ptrdiff_t>(i),
                marked.begin() + static_cast<std::ptrdiff_t>(i + w + 1), 1);
  }
  for (std::size_t i = 0; i < n;) {
    if (!marked[i]) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < n && marked[j + 1]) ++j;
    out.push_back({i, j});
    i = j + 1;
  }
  return out;
}

std::size_t windowSamples(const Signal& s, const Thresholds& th) {
  return static_cast<std::size_t>(std::ceil(th.cluster_min_s / s.dt - 1e-9));
}

// The rest a leaf stretch belongs to: from when the tip comes within `radius` of the leaf's
// centroid and stays there until the leaf, to when it leaves that ball after it (bounded by
// the neighbouring leaves). So the event is the arrival "within 1.5 mm of where it stops"
// whichever radius found the leaf: a slow approach does not move it by the creep at its end.
Stretch restAround(const Signal& s, const Stretch& leaf, std::size_t lo, std::size_t hi, double radius) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t k = leaf.first; k <= leaf.last; ++k) c += s.p[k];
  c /= static_cast<double>(leaf.last - leaf.first + 1);
  Stretch out = leaf;
  while (out.first > lo && (s.p[out.first - 1] - c).norm() <= radius) --out.first;
  while (out.last < hi && (s.p[out.last + 1] - c).norm() <= radius) ++out.last;
  return out;
}

bool holdsAny(const std::vector<Stretch>& finer, const Stretch& r) {
  return std::any_of(finer.begin(), finer.end(),
                     [&](const Stretch& f) { return f.first <= r.last && f.last >= r.first; });
}

}  // namespace

std::vector<Event> plainClusters(const Signal& s, const Thresholds& th, double radius_mm) {
  std::vector<Event> out;
  for (const Stretch& r : markedStretches(s, windowSamples(s, th), radius_mm, th.cluster_reference))
    out.push_back({EventType::kCluster, s.t[r.first], s.t[r.last], 0.0});
  return out;
}

std::vector<Event> movementClusters(const Signal& s, const Thresholds& th) {
  const std::size_t w = windowSamples(s, th);
  const int levels = std::max(th.cluster_levels, 1);
  std::vector<std::vector<Stretch>> at(static_cast<std::size_t>(levels));
  for (int k = 0; k < levels; ++k)
    at[static_cast<std::size_t>(k)] =
        markedStretches(s, w, th.cluster_radius_mm / std::pow(2.0, k), th.cluster_reference);
  std::vector<std::pair<Stretch, double>> leaves;
  for (std::size_t k = 0; k < at.size(); ++k) {
    const bool finest = k + 1 == at.size();
    const double weakness =
        at.size() > 1 ? static_cast<double>(at.size() - 1 - k) / static_cast<double>(at.size() - 1) : 0.0;
    for (const Stretch& r : at[k])
      if (finest || !holdsAny(at[k + 1], r)) leaves.emplace_back(r, weakness);
  }
  std::sort(leaves.begin(), leaves.end(), [](const auto& a, const auto& b) { return a.first.first < b.first.first; });
  std::vector<Event> out;
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    const std::size_t lo = i > 0 ? leaves[i - 1].first.last : 0;
    const std::size_t hi = i + 1 < leaves.size() ? leaves[i + 1].first.first : s.size() - 1;
    const Stretch rest = restAround(s, leaves[i].first, lo, hi, th.cluster_radius_mm);
    out.push_back({EventType::kCluster, s.t[rest.first], s.t[rest.last], leaves[i].second});
  }
  return out;
}

std::vector<Event> departures(const std::vector<Event>& clusters) {
  std::vector<Event> out;
  for (const Event& c : clusters)
    if (c.type == EventType::kCluster) out.push_back({EventType::kDeparture, c.t_leave, c.t_leave});
  return out;
}

std::vector<Event> gripChanges(const Signal& s) {
  std::vector<Event> out;
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s.grip[i] != s.grip[i - 1]) {
      const EventType e = s.grip[i] ? EventType::kGripClose : EventType::kGripOpen;
      out.push_back({e, s.t[i], s.t[i]});
    }
  return out;
}

namespace {

// A significant change of the direction angle: its step index and sign.
struct Step {
  std::size_t index;
  int sign;
};

// Counts steps of sign `dir` walking from j in direction `way` through the significant
// steps, stopping when more than `allowed` steps of the other sign were met.
int tolerantRun(const std::vector<Step>& steps, std::ptrdiff_t j, int way, int dir, int allowed) {
  int count = 0, disturbances = 0;
  for (std::ptrdiff_t i = j; i >= 0 && i < static_cast<std::ptrdiff_t>(steps.size()); i += way) {
    if (steps[static_cast<std::size_t>(i)].sign == dir) {
      ++count;
    } else if (++disturbances > allowed) {
      break;
    }
  }
  return count;
}

// How far the angle at k stands out over [lo, hi] on the side of an extremum of sign dir.
double prominence(const std::vector<double>& angle, std::size_t k, std::size_t lo, std::size_t hi, int dir) {
  double far = angle[k];
  for (std::size_t i = lo; i <= hi; ++i) far = dir > 0 ? std::min(far, angle[i]) : std::max(far, angle[i]);
  return dir * (angle[k] - far);
}

// The second reading of "extremum of the angle": a vertex that is the extreme angle within
// turn_runs steps on both sides and stands out by turn_prominence_rad on each side. A
// corner (the tip coming down onto the contact and winding on at once) turns in two or
// three big steps, so it never shows ten ascents, yet it is the turn the task means; a
// smooth turn is found by both readings. Added where no event of the first reading lies
// within turn_runs steps; the tasklet patterns decide among them.
void addSharpTurns(const std::vector<double>& angle, const std::vector<double>& times, const Thresholds& th,
                   std::vector<Event>& out) {
  const auto w = static_cast<std::size_t>(th.turn_runs);
  if (angle.size() < 2 * w + 1) return;
  const std::size_t first_rule = out.size();
  std::vector<std::size_t> found;
  for (std::size_t k = w; k + w < angle.size(); ++k)
    for (int dir : {1, -1}) {
      if (prominence(angle, k, k - w, k + w, -dir) > 0.0) continue;  // not the extreme of its window
      if (std::min(prominence(angle, k, k - w, k, dir), prominence(angle, k, k, k + w, dir)) < th.turn_prominence_rad)
        continue;
      if (!found.empty() && k - found.back() <= w) continue;
      found.push_back(k);
    }
  for (std::size_t k : found) {
    const double t = times[std::min(k, times.size() - 1)];
    const double reach = times[std::min(k + w, times.size() - 1)] - times[k > w ? k - w : 0];
    const bool near_rule = std::any_of(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(first_rule),
                                       [&](const Event& e) { return std::abs(e.t - t) <= 0.5 * reach; });
    if (!near_rule) out.push_back({EventType::kTurningPoint, t, t, 0.0});
  }
  std::sort(out.begin(), out.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
}

}  // namespace

std::vector<Event> turningPoints(const Signal& s, const Eigen::Vector3d& up, const Thresholds& th) {
  std::vector<Event> out;
  if (s.size() < 3) return out;
  // Arc-length resampling of the path.
  std::vector<Eigen::Vector3d> pts{s.p.front()};
  std::vector<double> times{s.t.front()};
  double carried = 0.0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const Eigen::Vector3d a = s.p[i - 1], b = s.p[i];
    const double len = (b - a).norm();
    double pos = th.turn_step_mm - carried;
    while (pos <= len) {
      const double u = pos / len;
      pts.emplace_back(a + u * (b - a));
      times.push_back(s.t[i - 1] + u * (s.t[i] - s.t[i - 1]));
      pos += th.turn_step_mm;
    }
    carried = len - (pos - th.turn_step_mm);
  }
  if (pts.size() < 4) return out;
  std::vector<double> angle;
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    const Eigen::Vector3d d = (pts[k + 1] - pts[k]).normalized();
    angle.push_back(std::acos(std::clamp(d.dot(up), -1.0, 1.0)));
  }
  // Ascents and descents; changes below turn_epsilon_rad are neither (a straight line has none).
  std::vector<Step> steps;
  for (std::size_t k = 0; k + 1 < angle.size(); ++k) {
    const double d = angle[k + 1] - angle[k];
    if (std::abs(d) > th.turn_epsilon_rad) steps.push_back({k, d > 0 ? 1 : -1});
  }
  std::size_t last = 0;
  bool any = false;
  for (std::size_t j = 1; j < steps.size(); ++j) {
    const int dir = steps[j - 1].sign;  // +1: a maximum (ascents, then descents)
    if (steps[j].sign != -dir) continue;
    const int before = tolerantRun(steps, static_cast<std::ptrdiff_t>(j) - 1, -1, dir, th.turn_disturbances);
    const int after = tolerantRun(steps, static_cast<std::ptrdiff_t>(j), +1, -dir, th.turn_disturbances);
    if (before < th.turn_runs || after < th.turn_runs) continue;
    // The vertex where the angle turns: between the last ascent and the first descent.
    std::size_t vertex = (steps[j - 1].index + 1 + steps[j].index + 1) / 2;
    // Disturbances may let the runs pass a few steps early: take the extreme angle nearby.
    const auto reach = static_cast<std::size_t>(th.turn_runs);
    const std::size_t lo = vertex > reach ? vertex - reach : 0, hi = std::min(vertex + reach, angle.size() - 1);
    for (std::size_t k = lo; k <= hi; ++k)
      if (dir * (angle[k] - angle[vertex]) > 0) vertex = k;
    if (any && vertex - last < static_cast<std::size_t>(th.turn_runs)) continue;  // one event per extremum
    any = true;
    last = vertex;
    out.push_back({EventType::kTurningPoint, times[std::min(vertex, times.size() - 1)],
                   times[std::min(vertex, times.size() - 1)]});
  }
  addSharpTurns(angle, times, th, out);
  return out;
}

Eigen::Isometry3d taskFrame(const Eigen::Vector3d& first, const Eigen::Vector3d& second) {
  Eigen::Vector3d x = second - first;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  if (std::abs(x.dot(up)) > 0.99) up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d y = (up - up.dot(x) * x).normalized();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = x.cross(y);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = r;
  T.translation() = first;
  return T;
}

namespace {

int gripAt(const Signal& s, double time) { return s.grip[s.index(time)]; }

// The finest cluster radius: a tip within it of a point has not moved off it.
double stillRadius(const Thresholds& th) {
  return th.cluster_radius_mm / std::pow(2.0, std::max(th.cluster_levels, 1) - 1);
}

// Leaving the leading idle chunk: the tip first goes further than cluster_radius_mm from
// where it is at `from`; the departure is the last instant before that at which it was
// still within the finest radius of that point. No window length or speed is involved, so
// slow and fast first motions leave at the same place.
double departure(const Signal& s, double from, const Thresholds& th) {
  const std::size_t i0 = s.index(from);
  std::size_t exit = i0;
  while (exit + 1 < s.size() && (s.p[exit] - s.p[i0]).norm() <= th.cluster_radius_mm) ++exit;
  std::size_t still = i0;
  for (std::size_t i = i0; i < exit; ++i)
    if ((s.p[i] - s.p[i0]).norm() <= stillRadius(th)) still = i;
  return s.t[still];
}

// Arriving in the trailing idle chunk: the mirror image of departure() from the last
// sample; the recording's end where the tip rests there for less than cluster_min_s.
double arrival(const Signal& s, const Thresholds& th) {
  const std::size_t last = s.size() - 1;
  std::size_t entry = last;
  while (entry > 0 && (s.p[entry - 1] - s.p[last]).norm() <= th.cluster_radius_mm) --entry;
  std::size_t still = last;
  for (std::size_t i = last + 1; i-- > entry;)
    if ((s.p[i] - s.p[last]).norm() <= stillRadius(th)) still = i;
  if (s.t[last] - s.t[entry] < th.cluster_min_s) return s.t[last];
  return s.t[still];
}

// Whether a tasklet of the task ends on a departure (only then are departures events).
bool endsOnDeparture(const Task& task) {
  for (const TrackDef& t : task.tracks)
    for (const TaskletDef& d : t.tasklets)
      if (d.end == EventType::kDeparture) return true;
  return false;
}

// Where a track leaves its leading idle chunk: when the tip moves on, or earlier at a gripper
// change inside the chunk (a hand that grasps without moving has begun the task).
double leadingStart(const Signal& s, double from, double leave) {
  for (const Event& g : gripChanges(s))
    if (g.t > from && g.t < leave) return g.t;
  return std::max(from, leave);
}

}  // namespace

namespace {

// The reach into the initial condition (task.md "Lead-in") of a track with a lead-in, where the
// demonstration does not start in it: from the track's departure out of its first rest to the
// instant the condition first holds. Empty where it holds from the first sample, or the reach
// is shorter than the lead-in's minimum duration.
std::optional<TrackSpan> leadIn(const TrackDef& track, const Signal& s, double condition_t, const Thresholds& th) {
  if (!track.lead_in || s.size() < 2 || condition_t <= s.t.front() + 0.5 * s.dt) return std::nullopt;
  TrackSpan span{s.t.front(), condition_t};
  span.t0 = std::min(std::max(departure(s, span.t0, th), span.t0), span.t1);
  if (span.t1 - span.t0 < std::max(track.lead_in->min_duration_s, 2.0 * s.dt)) return std::nullopt;
  return span;
}

}  // namespace

PrepareResult prepare(const Task& task, const io::Recording& recording) {
  PrepareResult out;
  Prepared& pr = out.prepared;
  const Thresholds& th = task.thresholds;
  std::vector<int> learned;
  for (const TrackDef& t : task.tracks) {
    if (!t.learned) continue;
    const auto it = recording.tracks.find(t.id);
    if (it == recording.tracks.end() || it->second.size() < 2) {
      out.reason = "track " + std::to_string(t.id) + ": missing from the demonstration (the task learns it)";
      return out;
    }
    pr.signals[t.id] = resampleTrack(t.id, it->second, th);
    learned.push_back(t.id);
  }
  // The initial condition: every learned track in its initial grip state for initial_hold_s.
  double first = -1e300, last = 1e300;
  for (int id : learned) {
    first = std::max(first, pr.signals[id].t.front());
    last = std::min(last, pr.signals[id].t.back());
  }
  double held_since = 0.0;
  bool holding = false, found = false;
  for (double t = first; t <= last && !found; t += th.resample_dt_s) {
    bool ok = true;
    for (int id : learned) ok = ok && gripAt(pr.signals[id], t) == task.trackAt(id).initial_grip;
    if (!ok) {
      holding = false;
      continue;
    }
    if (!holding) held_since = t;
    holding = true;
    if (t - held_since >= th.initial_hold_s) found = true;
  }
  if (!found) {
    std::string states;
    for (int id : learned)
      states += " track " + std::to_string(id) + (task.trackAt(id).initial_grip ? " closed" : " open") + ";";
    out.reason = "initial condition: never held for " + std::to_string(th.initial_hold_s) +
                 " s (expected grippers:" + states + ")";
    return out;
  }
  pr.condition_t = held_since;
  for (int id : learned) {
    const Signal& s = pr.signals[id];
    TrackSpan span{std::max(held_since, s.t.front()), s.t.back()};
    span.t0 = leadingStart(s, span.t0, departure(s, span.t0, th));
    span.t1 = std::max(arrival(s, th), span.t0);
    // The trailing chunk never swallows a gripper change: a slow last motion that merged
    // with the final rest then ends with the recording.
    for (const Event& g : gripChanges(s))
      if (g.t > span.t1) span.t1 = s.t.back();
    if (span.t1 - span.t0 < 2.0 * th.cluster_min_s) {
      out.reason = "track " + std::to_string(id) +
                   ": no motion after the initial condition holds (t=" + std::to_string(held_since) + " s)";
      return out;
    }
    pr.spans[id] = span;
    if (const auto lead = leadIn(task.trackAt(id), s, held_since, th)) pr.lead_ins[id] = *lead;
  }
  const Eigen::Vector3d a = pr.signals[learned[0]].positionAt(pr.spans[learned[0]].t0);
  const Eigen::Vector3d b =
      learned.size() > 1 ? pr.signals[learned[1]].positionAt(pr.spans[learned[1]].t0) : a + Eigen::Vector3d::UnitX();
  pr.basis_T_task = taskFrame(a, b);
  const Eigen::Vector3d up = pr.basis_T_task.linear().col(1);
  for (int id : learned) {
    const Signal& s = pr.signals[id];
    const TrackSpan span = pr.spans[id];
    std::vector<Event> all = movementClusters(s, th);
    if (endsOnDeparture(task))  // only then: every event is a knot of the stored splines
      for (const Event& e : departures(all)) all.push_back(e);
    for (const Event& e : gripChanges(s)) all.push_back(e);
    for (const Event& e : turningPoints(s, up, th)) all.push_back(e);
    std::vector<Event> inside;
    for (const Event& e : all)
      if (e.t > span.t0 + 1e-9 && e.t <= span.t1 + 1e-9) inside.push_back(e);
    std::sort(inside.begin(), inside.end(), [](const Event& x, const Event& y) { return x.t < y.t; });
    pr.events[id] = std::move(inside);
  }
  return out;
}

std::vector<Eigen::Vector3d> smoothPath(const Signal& s, double t0, double t1, const std::vector<double>& keep, int n,
                                        double knot_spacing_s) {
  std::vector<double> knots{t0};
  for (double t = t0 + knot_spacing_s; t < t1 - 0.5 * knot_spacing_s; t += knot_spacing_s) knots.push_back(t);
  if (t1 > t0) knots.push_back(t1);
  for (double k : keep)
    if (k > t0 && k < t1) knots.push_back(k);
  std::sort(knots.begin(), knots.end());
  knots.erase(std::unique(knots.begin(), knots.end(), [&](double a, double b) { return b - a < 0.25 * s.dt; }),
              knots.end());
  std::vector<Eigen::Vector3d> values;
  values.reserve(knots.size());
  for (double k : knots) values.push_back(s.positionAt(k));
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(n));
  std::size_t seg = 0;
  for (int i = 0; i < n; ++i) {
    const double t = n == 1 ? t0 : t0 + (t1 - t0) * i / (n - 1);
    while (seg + 2 < knots.size() && knots[seg + 1] < t) ++seg;
    if (knots.size() == 1) {
      out.push_back(values[0]);
      continue;
    }
    const std::size_t i1 = seg, i2 = seg + 1;
    const std::size_t i0 = i1 == 0 ? 0 : i1 - 1, i3 = std::min(i2 + 1, knots.size() - 1);
    const double h = knots[i2] - knots[i1];
    const double u = h > 0 ? std::clamp((t - knots[i1]) / h, 0.0, 1.0) : 0.0;
    // Catmull-Rom tangents from non-uniform knot spacing (finite differences).
    const Eigen::Vector3d m1 = (values[i2] - values[i0]) / std::max(knots[i2] - knots[i0], 1e-9) * h;
    const Eigen::Vector3d m2 = (values[i3] - values[i1]) / std::max(knots[i3] - knots[i1], 1e-9) * h;
    const double u2 = u * u, u3 = u2 * u;
    out.emplace_back((2 * u3 - 3 * u2 + 1) * values[i1] + (u3 - 2 * u2 + u) * m1 + (-2 * u3 + 3 * u2) * values[i2] +
                     (u3 - u2) * m2);
  }
  return out;
}

}  // namespace aramis::skill
