#include "aramis/skill/decomposition.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <tuple>

namespace aramis::skill {

PlaneFit fitPlane(const std::vector<Eigen::Vector3d>& points) {
  PlaneFit fit;
  if (points.empty()) return fit;
  for (const auto& p : points) fit.centroid += p;
  fit.centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) scatter += (p - fit.centroid) * (p - fit.centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  fit.normal = eig.eigenvectors().col(0).normalized();  // smallest eigenvalue: the TLS normal
  fit.rms = std::sqrt(std::max(eig.eigenvalues()(0), 0.0) / static_cast<double>(points.size()));
  return fit;
}

double windingNumber(const std::vector<Eigen::Vector3d>& path, const std::vector<Eigen::Vector3d>& centre,
                     const Eigen::Vector3d& normal) {
  Eigen::Vector3d u = normal.unitOrthogonal();
  const Eigen::Vector3d v = normal.cross(u).normalized();
  double total = 0.0, prev = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector3d r = path[i] - centre[std::min(i, centre.size() - 1)];
    const double a = std::atan2(r.dot(v), r.dot(u));
    if (i > 0) {
      double d = a - prev;
      while (d > std::numbers::pi) d -= 2 * std::numbers::pi;
      while (d < -std::numbers::pi) d += 2 * std::numbers::pi;
      total += d;
    }
    prev = a;
  }
  return total / (2 * std::numbers::pi);
}

namespace {

std::string fmt(double v, int precision = 3) {
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

std::string label(const TaskletDef& d) {
  return "track " + std::to_string(d.id.track) + ", tasklet " + d.id.str() + " (" + toString(d.type) + ")";
}

// The lead-in primitives (task.md "Lead-in") of the tracks that start outside their initial
// grip state, TRACK.0, for a decomposition keyed by tasklet.
void addLeadIns(const Task& task, const Prepared& demo, std::map<TaskletRef, PrimitiveSpan>& spans) {
  for (const auto& [track, lead] : demo.lead_ins) {
    const TaskletDef& def = *task.trackAt(track).lead_in;
    spans[def.id] =
        PrimitiveSpan{def.id,  def.type, lead.t0,
                      lead.t1, lead.t0,  lead.t1,
                      def.end, 0.0,      "lead-in: reaches the initial grip state at t=" + fmt(lead.t1, 6) + " s"};
  }
}

std::vector<Eigen::Vector3d> pointsBetween(const Signal& s, double t0, double t1) {
  std::vector<Eigen::Vector3d> pts;
  for (std::size_t i = s.index(t0); i <= s.index(t1) && i < s.size(); ++i) pts.push_back(s.p[i]);
  return pts;
}

double chordDeviation(const std::vector<Eigen::Vector3d>& pts, double& rms_mm) {
  const Eigen::Vector3d& a = pts.front();
  const Eigen::Vector3d& b = pts.back();
  const Eigen::Vector3d ab = b - a;
  const double len2 = std::max(ab.squaredNorm(), 1e-12);
  double sum = 0.0;
  for (const auto& p : pts) {
    const double u = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
    sum += (p - (a + u * ab)).squaredNorm();
  }
  rms_mm = std::sqrt(sum / static_cast<double>(pts.size()));
  return rms_mm / std::max(std::sqrt(len2), 10.0);
}

// The tasklet's grip rule (task.md `grip`) other than `held`: empty when it holds. A synced end
// is another track's event: the state may follow it within the sync tolerance.
std::string gripRuleFailure(const TaskletDef& def, const Signal& s, std::size_t i1, double sync_tolerance_s) {
  if (def.grip != GripRule::kEndsClosed && def.grip != GripRule::kEndsOpen) return {};
  const int wanted = def.grip == GripRule::kEndsClosed ? 1 : 0;
  const double until = s.t[std::min(i1, s.size() - 1)] + (def.end == EventType::kSynced ? sync_tolerance_s : 0.0);
  for (std::size_t i = std::min(i1, s.size() - 1); i < s.size() && s.t[i] <= until + 1e-9; ++i)
    if (s.grip[i] == wanted) return {};
  return wanted ? "does not end with the gripper closed" : "does not end with the gripper open";
}

// The centre the loops are counted around, per point of the primitive: the other track's
// tip, or (not registered) the loop's own centroid carried along by the other track's motion.
std::vector<Eigen::Vector3d> loopCentres(const TaskletDef& def, const Signal& s, const Signal& other,
                                         const std::vector<Eigen::Vector3d>& pts, std::size_t i0, std::size_t i1) {
  std::vector<Eigen::Vector3d> centre;
  for (std::size_t i = i0; i <= i1 && i < s.size(); ++i) centre.push_back(other.positionAt(s.t[i]));
  if (def.loops_registered || centre.empty()) return centre;
  const Eigen::Vector3d start = centre.front();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < pts.size() && k < centre.size(); ++k) mean += pts[k] - (centre[k] - start);
  mean /= static_cast<double>(std::min(pts.size(), centre.size()));
  for (Eigen::Vector3d& c : centre) c = mean + (c - start);
  return centre;
}

}  // namespace

TaskletCheck checkTasklet(const Task& task, const TaskletDef& def, const Prepared& demo, double t0, double t1) {
  const Thresholds& th = task.thresholds;
  TaskletCheck c;
  const Signal& s = demo.signals.at(def.id.track);
  const double duration = t1 - t0;
  if (duration < std::max(def.min_duration_s, s.dt) - 1e-9) {
    c.detail = "lasts " + fmt(duration) + " s, shorter than its minimum " + fmt(def.min_duration_s) + " s";
    return c;
  }
  const std::vector<Eigen::Vector3d> pts = pointsBetween(s, t0, t1);
  std::ostringstream why;
  why << "t " << fmt(t0, 6) << ".." << fmt(t1, 6) << " s";
  // The gripper state is held from the start up to the end event.
  const std::size_t i0 = s.index(t0), i1 = s.index(t1);
  if (const std::string bad = gripRuleFailure(def, s, i1, th.sync_tolerance_s); !bad.empty()) {
    c.detail = bad;
    return c;
  }
  std::size_t differ = 0;
  for (std::size_t i = i0; i < i1; ++i) differ += s.grip[i] != s.grip[i0];
  const double changed =
      i1 > i0 && def.grip == GripRule::kHeld ? static_cast<double>(differ) / static_cast<double>(i1 - i0) : 0.0;
  if (changed > 0.5) {
    c.detail = "does not hold the gripper " + std::string(s.grip[i0] ? "closed" : "open") + ": changed for " +
               fmt(100 * changed, 2) + "% of its time";
    return c;
  }
  c.cost += changed;
  if (changed > 0) why << ", gripper toggled " << fmt(100 * changed, 2) << "% of the time";
  switch (def.type) {
    case TaskletType::kLinear:
    case TaskletType::kForce: {
      double rms = 0.0;
      const double dev = chordDeviation(pts, rms);
      if (dev > th.linear_max_deviation) {
        c.detail = "is not straight: RMS distance " + fmt(rms) + " mm from the chord is " + fmt(dev) +
                   " of its length (limit " + fmt(th.linear_max_deviation) + ")";
        return c;
      }
      c.cost += dev / th.linear_max_deviation;
      why << ", straight (deviation " << fmt(dev) << ")";
      break;
    }
    case TaskletType::k2d: {
      const PlaneFit plane = fitPlane(pts);
      if (plane.rms > th.plane_rms_mm) {
        c.detail = "plane-fit RMS error " + fmt(plane.rms) + " mm above threshold " + fmt(th.plane_rms_mm) + " mm";
        return c;
      }
      c.cost += plane.rms / th.plane_rms_mm;
      why << ", planar (RMS " << fmt(plane.rms) << " mm)";
      if (def.min_loops > 0.0) {
        const auto it = demo.signals.find(def.loops_around);
        if (it == demo.signals.end()) {
          c.detail = "track " + std::to_string(def.loops_around) + " to wind around is not in the demonstration";
          return c;
        }
        const std::vector<Eigen::Vector3d> centre = loopCentres(def, s, it->second, pts, i0, i1);
        const double w = std::abs(windingNumber(pts, centre, plane.normal));
        if (w < def.min_loops) {
          c.detail = "winds " + fmt(w) + " loops around track " + std::to_string(def.loops_around) + ", fewer than " +
                     fmt(def.min_loops);
          return c;
        }
        why << ", " << fmt(w) << " loops around track " << def.loops_around;
      }
      break;
    }
    case TaskletType::kSync:
    case TaskletType::kRelease: break;
  }
  c.ok = true;
  c.detail = why.str();
  return c;
}

namespace {

bool isLearned(const Task& task, const TaskletRef& r) {
  const TrackDef* track = task.track(r.track);
  return track != nullptr && track->learned;
}

// Tasklets in an order where every tasklet's start and synced end are known when it is reached.
std::vector<const TaskletDef*> searchOrder(const Task& task) {
  std::vector<const TaskletDef*> order;
  std::map<TaskletRef, bool> done;
  std::vector<const TaskletDef*> all;
  for (const TrackDef& t : task.tracks)
    if (t.learned)
      for (const TaskletDef& d : t.tasklets) all.push_back(&d);
  auto prevDone = [&](const TaskletRef& r) { return r.index == 1 || done[{r.track, r.index - 1}]; };
  while (order.size() < all.size()) {
    bool progressed = false;
    for (const TaskletDef* d : all) {
      if (done[d->id] || !prevDone(d->id)) continue;
      if (d->end_ref && isLearned(task, *d->end_ref) && !done[*d->end_ref]) continue;
      if (d->partner && isLearned(task, *d->partner) && !prevDone(*d->partner)) continue;
      bool ready = true;
      for (const Relation& r : task.relations) {
        if (r.kind != RelationKind::kSame) continue;
        const TaskletRef other = r.a == d->id ? r.b : r.b == d->id ? r.a : TaskletRef{};
        if (other.track != 0 && isLearned(task, other) && !prevDone(other)) ready = false;
      }
      if (!ready) continue;
      done[d->id] = true;
      order.push_back(d);
      progressed = true;
      break;
    }
    if (!progressed) break;  // unreachable for tasks that passed parseTask's checks
  }
  return order;
}

struct Candidate {
  double t1 = 0.0, t_leave = 0.0;
  EventType type = EventType::kNone;
  double weakness = 0.0;  // clusters: see Event::weakness
};

// A tasklet with `until_departure_s` (task.md) ends where the tip leaves the movement cluster
// its end event lies in, when that follows within the given time: the hand rests while its
// jaws act and the next motion begins at the departure.
Candidate endCandidate(const TaskletDef& d, const std::vector<Event>& events, const Event& e) {
  Candidate c{e.t, e.t_leave, e.type, e.weakness};
  if (d.until_departure_s <= 0.0) return c;
  for (const Event& k : events)
    if (k.type == EventType::kCluster && k.t <= e.t && k.t_leave > e.t && k.t_leave - e.t <= d.until_departure_s)
      c.t1 = c.t_leave = k.t_leave;
  return c;
}

class Search {
 public:
  Search(const Task& task, const Prepared& demo, const SearchOptions& opt)
      : task_(task), demo_(demo), opt_(opt), order_(searchOrder(task)) {}

  Decomposition run() {
    dfs(0, 0.0);
    Decomposition d;
    d.nodes = nodes_;
    d.trace = trace();
    if (!best_.empty()) {
      d.accepted = true;
      addLeadIns(task_, demo_, best_);
      for (const auto& [ref, span] : best_) d.primitives.push_back(span);
      return d;
    }
    d.reason = failure_.empty() ? "no decomposition found" : failure_;
    return d;
  }

 private:
  // Start of a tasklet: its predecessor's end (or the track start), aligned with '=' partners.
  std::pair<double, double> startOf(const TaskletDef& d) const {
    auto own = [&](const TaskletRef& r) {
      if (r.index == 1) {
        const TrackSpan& s = demo_.spans.at(r.track);
        return std::pair{s.t0, s.t0};
      }
      const PrimitiveSpan& p = assigned_.at({r.track, r.index - 1});
      return std::pair{p.t1, p.t_leave};
    };
    auto [t0, motion] = own(d.id);
    double aligned = t0;
    std::vector<TaskletRef> partners;
    if (d.partner && isLearned(task_, *d.partner)) partners.push_back(*d.partner);
    for (const Relation& r : task_.relations)
      if (r.kind == RelationKind::kSame && (r.a == d.id || r.b == d.id)) partners.push_back(r.a == d.id ? r.b : r.a);
    for (const TaskletRef& p : partners)
      if (isLearned(task_, p)) aligned = std::max(aligned, own(p).first);
    return {aligned, std::max(motion, aligned)};
  }

  std::vector<Candidate> candidates(const TaskletDef& d, double t0) const {
    std::vector<Candidate> out;
    if (d.end == EventType::kSynced) {
      const auto it = assigned_.find(*d.end_ref);
      if (it != assigned_.end()) out.push_back({it->second.t1, it->second.t1, EventType::kSynced});
      return out;
    }
    if (d.end == EventType::kRecordingEnd) {
      const double e = demo_.spans.at(d.id.track).t1;
      if (e > t0) out.push_back({e, e, EventType::kRecordingEnd});
      return out;
    }
    const Signal& s = demo_.signals.at(d.id.track);
    for (const Event& e : demo_.events.at(d.id.track))
      if (e.type == d.end && e.t > t0 && gripHeldAfter(d, s, e))
        out.push_back(waitFor(d, endCandidate(d, demo_.events.at(d.id.track), e)));
    return out;
  }

  // `min_hold_s` (task.md): a grip end counts only where the gripper keeps its new state that long
  // (a jaw that closes and opens again at once has failed to grasp); held up to the track's end counts.
  static bool gripHeldAfter(const TaskletDef& d, const Signal& s, const Event& e) {
    if (d.min_hold_s <= 0.0 || (e.type != EventType::kGripOpen && e.type != EventType::kGripClose)) return true;
    const int state = e.type == EventType::kGripClose ? 1 : 0;
    for (std::size_t i = s.index(e.t); i < s.size() && s.t[i] < e.t + d.min_hold_s - 1e-9; ++i)
      if (s.grip[i] != state) return false;
    return true;
  }

  // `waits_for` (task.md): where the other track's event follows this end within the limit, the
  // tasklet ends at the last such event: the gesture is over when both hands have acted. Where this
  // tip rests then, `until_departure_s` applies as to the end event: it ends when the tip moves on.
  Candidate waitFor(const TaskletDef& d, Candidate c) const {
    if (d.waits_for_track == 0) return c;
    const auto it = demo_.events.find(d.waits_for_track);
    if (it == demo_.events.end()) return c;
    const double from = c.t1;
    double waited = from;
    for (const Event& k : it->second)
      if (k.type == d.waits_for_event && k.t > from && k.t <= from + d.waits_for_s + 1e-9) waited = k.t;
    if (waited == from) return c;
    const Candidate moved = endCandidate(d, demo_.events.at(d.id.track), Event{c.type, waited, waited, c.weakness});
    c.t1 = moved.t1;
    c.t_leave = std::max(c.t_leave, moved.t_leave);
    return c;
  }

  // Earlier candidates at least as strong as candidate i: the thesis takes the first event,
  // so skipping one of those costs; skipping a weaker one (slow motion) does not.
  static double strongerBefore(const std::vector<Candidate>& cands, std::size_t i) {
    double n = 0.0;
    for (std::size_t k = 0; k < i; ++k) n += cands[k].weakness <= cands[i].weakness + 1e-9 ? 1.0 : 0.0;
    return n;
  }

  TaskletCheck cachedCheck(const TaskletDef& d, double t0, double t1) {
    const Signal& s = demo_.signals.at(d.id.track);
    const auto key = std::make_tuple(d.id, s.index(t0), s.index(t1));
    const auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    return cache_[key] = checkTasklet(task_, d, demo_, t0, t1);
  }

  // Relations between this tasklet and already assigned ones; empty when all hold.
  std::string relationFailure(const PrimitiveSpan& p) const {
    const Thresholds& th = task_.thresholds;
    for (const Relation& r : task_.relations) {
      if (!(r.a == p.id || r.b == p.id)) continue;
      const TaskletRef other = r.a == p.id ? r.b : r.a;
      const auto it = assigned_.find(other);
      if (it == assigned_.end()) continue;
      const PrimitiveSpan& a = r.a == p.id ? p : it->second;
      const PrimitiveSpan& b = r.a == p.id ? it->second : p;
      if (r.kind == RelationKind::kBefore && a.t1 > b.motion_t0 + th.before_tolerance_s)
        return "relation " + r.str() + " violated: " + a.id.str() + " ends at t=" + fmt(a.t1, 6) + " s, after " +
               b.id.str() + " starts at t=" + fmt(b.motion_t0, 6) + " s";
      if (r.kind == RelationKind::kSame && std::abs(a.t1 - b.t1) > th.sync_tolerance_s)
        return "relation " + r.str() + " violated: the ends differ by " + fmt(std::abs(a.t1 - b.t1)) +
               " s (tolerance " + fmt(th.sync_tolerance_s) + " s)";
      if (r.kind == RelationKind::kExclusive && a.motion_t0 < b.t1 && b.motion_t0 < a.t1)
        return "relation " + r.str() + " violated: both run between t=" + fmt(std::max(a.motion_t0, b.motion_t0), 6) +
               " and " + fmt(std::min(a.t1, b.t1), 6) + " s";
    }
    return {};
  }

  void fail(std::size_t depth, const std::string& why, double from_t) {
    if (failure_.empty() || depth > failure_depth_) {
      failure_depth_ = depth;
      failure_ = why;
      stopped_at_ = order_[depth]->id;
      stopped_from_ = from_t;
    }
  }

  // Remembers a weighed candidate (its first visit) for the trace.
  void note(const TaskletRef& id, const Candidate& c, bool ok, double cost, const std::string& detail) {
    auto& list = weighed_[id];
    for (const CandidateTrace& w : list)
      if (std::abs(w.t1 - c.t1) < 1e-9) return;
    list.push_back({c.t1, c.type, ok, cost, detail});
  }

  SearchTrace trace() const {
    SearchTrace tr;
    tr.stopped_at = best_.empty() ? stopped_at_ : TaskletRef{};
    tr.stopped_from_t = best_.empty() ? stopped_from_ : 0.0;
    for (const TaskletDef* d : order_) {
      TaskletTrace t{d->id, {}, false, 0.0};
      if (const auto it = weighed_.find(d->id); it != weighed_.end()) t.candidates = it->second;
      std::sort(t.candidates.begin(), t.candidates.end(),
                [](const CandidateTrace& a, const CandidateTrace& b) { return a.t1 < b.t1; });
      if (const auto it = best_.find(d->id); it != best_.end()) {
        t.chosen = true;
        t.chosen_t1 = it->second.t1;
      }
      tr.tasklets.push_back(std::move(t));
    }
    return tr;
  }

  void dfs(std::size_t k, double cost) {
    if (k == order_.size()) {
      if (cost < best_cost_) {
        best_cost_ = cost;
        best_ = assigned_;
      }
      return;
    }
    if (++nodes_ > opt_.max_nodes) return;
    const TaskletDef& d = *order_[k];
    const auto [t0, motion_t0] = startOf(d);
    const std::vector<Candidate> cands = candidates(d, t0);
    if (cands.empty()) {
      fail(k,
           label(d) + ": missing event " + toString(d.end == EventType::kSynced ? EventType::kSynced : d.end) +
               " after t=" + fmt(motion_t0, 6) + " s (track ends at t=" + fmt(demo_.spans.at(d.id.track).t1, 6) + " s)",
           motion_t0);
      return;
    }
    struct Option {
      PrimitiveSpan span;
      double cost;
    };
    std::vector<Option> options;
    std::string first_failure;
    for (std::size_t i = 0; i < cands.size(); ++i) {
      const Candidate& c = cands[i];
      // A slow motion may merge with the idle cluster before it: the motion then starts no
      // later than its minimum duration before the candidate end.
      const double from = std::max(t0, std::min(motion_t0, c.t1 - std::max(d.min_duration_s, 0.05)));
      const TaskletCheck check = cachedCheck(d, from, c.t1);
      PrimitiveSpan span{d.id, d.type, t0, c.t1, from, c.t_leave, c.type, 0.0, check.detail};
      std::string failure;
      if (!check.ok) {
        failure = check.detail;
      } else {
        failure = relationFailure(span);
      }
      note(d.id, c, failure.empty(), check.cost, failure.empty() ? check.detail : failure);
      if (!failure.empty()) {
        if (first_failure.empty() || first_failure.find("shorter than") != std::string::npos)
          first_failure = failure + " (candidate end " + toString(c.type) + " at t=" + fmt(c.t1, 6) + " s)";
        continue;
      }
      span.cost = check.cost + opt_.weakness_weight * c.weakness + opt_.earliness_weight * strongerBefore(cands, i);
      span.why = "end " + std::string(toString(c.type)) + " at t=" + fmt(c.t1, 6) + " s (candidate " +
                 std::to_string(i + 1) + " of " + std::to_string(cands.size()) + "): " + check.detail;
      options.push_back({span, span.cost});
    }
    if (options.empty()) {
      fail(k, label(d) + ": " + first_failure, motion_t0);
      return;
    }
    std::stable_sort(options.begin(), options.end(), [](const Option& a, const Option& b) { return a.cost < b.cost; });
    for (const Option& o : options) {
      if (cost + o.cost >= best_cost_) continue;
      assigned_[d.id] = o.span;
      dfs(k + 1, cost + o.cost);
      assigned_.erase(d.id);
    }
  }

  const Task& task_;
  const Prepared& demo_;
  SearchOptions opt_;
  std::vector<const TaskletDef*> order_;
  std::map<TaskletRef, PrimitiveSpan> assigned_, best_;
  double best_cost_ = std::numeric_limits<double>::infinity();
  std::size_t nodes_ = 0;
  std::size_t failure_depth_ = 0;
  std::string failure_;
  TaskletRef stopped_at_;
  double stopped_from_ = 0.0;
  std::map<TaskletRef, std::vector<CandidateTrace>> weighed_;
  std::map<std::tuple<TaskletRef, std::size_t, std::size_t>, TaskletCheck> cache_;
};

}  // namespace

Decomposition decompose(const Task& task, const Prepared& demo, const SearchOptions& options) {
  return Search(task, demo, options).run();
}

namespace {

// The plain thesis events of a track: clusters by the single-radius rule around the window's
// first sample, the other events as detected.
std::vector<Event> greedyEvents(const Task& task, const Prepared& demo, int track) {
  Thresholds th = task.thresholds;
  th.cluster_reference = ClusterReference::kFirstSample;
  const TrackSpan span = demo.spans.at(track);
  std::vector<Event> out;
  for (const Event& e : demo.events.at(track))
    if (e.type != EventType::kCluster) out.push_back(e);
  for (const Event& e : plainClusters(demo.signals.at(track), th, th.cluster_radius_mm))
    if (e.t > span.t0 + 1e-9 && e.t <= span.t1 + 1e-9) out.push_back(e);
  std::stable_sort(out.begin(), out.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  return out;
}

}  // namespace

Decomposition decomposeGreedy(const Task& task, const Prepared& demo) {
  Decomposition out;
  std::map<int, std::vector<Event>> events;
  for (const auto& [track, list] : demo.events) events[track] = greedyEvents(task, demo, track);
  std::map<TaskletRef, PrimitiveSpan> assigned;
  for (const TaskletDef* d : searchOrder(task)) {
    double t0 = demo.spans.at(d->id.track).t0;
    if (d->id.index > 1) t0 = assigned.at({d->id.track, d->id.index - 1}).t1;
    PrimitiveSpan span{d->id, d->type, t0, 0.0, t0, 0.0, d->end, 0.0, "greedy first match"};
    bool found = false;
    if (d->end == EventType::kSynced) {
      const auto it = assigned.find(*d->end_ref);
      if (it != assigned.end()) {
        span.t1 = span.t_leave = it->second.t1;
        found = span.t1 > t0;
      }
    } else if (d->end == EventType::kRecordingEnd) {
      span.t1 = span.t_leave = demo.spans.at(d->id.track).t1;
      found = span.t1 > t0;
    } else {
      for (const Event& e : events.at(d->id.track))
        if (e.type == d->end && e.t > t0) {
          span.t1 = e.t;
          span.t_leave = e.t_leave;
          found = true;
          break;
        }
    }
    if (!found) {
      out.reason = label(*d) + ": missing event " + toString(d->end);
      return out;
    }
    if (d->id.index > 1) span.motion_t0 = assigned.at({d->id.track, d->id.index - 1}).t_leave;
    assigned[d->id] = span;
  }
  for (const auto& [ref, span] : assigned) {
    const TaskletDef& d = task.taskletAt(ref);
    if (d.type != TaskletType::k2d) continue;
    const PlaneFit plane = fitPlane(pointsBetween(demo.signals.at(ref.track), span.motion_t0, span.t1));
    if (plane.rms > task.thresholds.plane_rms_mm) {
      out.reason = label(d) + ": plane-fit RMS error " + fmt(plane.rms) + " mm above threshold";
      return out;
    }
  }
  out.accepted = true;
  addLeadIns(task, demo, assigned);
  for (const auto& [ref, span] : assigned) out.primitives.push_back(span);
  return out;
}

}  // namespace aramis::skill
