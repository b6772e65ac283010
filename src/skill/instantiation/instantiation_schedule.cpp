// Synchronization of the tracks (thesis 5.7.6), the slowing down of a piece too fast for a joint, and sampling
// at the robot cycle. A track waits, holding its
// pose, until the event its next tasklet relates to: '<' starts B (its link move included) after A ends, '='
// starts both together with equal durations (the shorter one is slowed down), '!=' moves the later one
// behind the other. Start times only ever grow, and the task's precedence graph is acyclic (checked when the
// task is loaded), so the iteration reaches its fixed point.
#include <algorithm>
#include <cmath>

#include "instantiation_detail.hpp"

namespace aramis::skill::inst {

namespace {

void equalDurations(const Task& task, std::map<std::string, TaskletInstance>& all) {
  for (int pass = 0; pass < 16; ++pass) {
    bool changed = false;
    for (const Relation& r : task.relations) {
      if (r.kind != RelationKind::kSame) continue;
      TaskletInstance& a = all.at(r.a.str());
      TaskletInstance& b = all.at(r.b.str());
      const double da = a.main.duration(), db = b.main.duration();
      if (std::abs(da - db) <= 1e-9) continue;
      TaskletInstance& shorter = da < db ? a : b;
      if (shorter.main.duration() > 0.0) shorter.main.scaleTime(std::max(da, db) / shorter.main.duration());
      changed = true;
    }
    if (!changed) return;
  }
}

bool pushTo(double& start, double at_least) {
  if (start + 1e-12 >= at_least) return false;
  start = at_least;
  return true;
}

bool trackOrder(const Task& task, std::map<std::string, TaskletInstance>& all) {
  bool changed = false;
  for (const TrackDef& t : task.tracks) {
    double free_at = 0.0;
    for (const TaskletDef& d : t.tasklets) {
      TaskletInstance& i = all.at(d.id.str());
      changed |= pushTo(i.start, free_at + i.lead());
      free_at = i.end();
    }
  }
  return changed;
}

bool relationOrder(const Task& task, std::map<std::string, TaskletInstance>& all) {
  bool changed = false;
  for (const Relation& r : task.relations) {
    TaskletInstance& a = all.at(r.a.str());
    TaskletInstance& b = all.at(r.b.str());
    switch (r.kind) {
      case RelationKind::kBefore: changed |= pushTo(b.start, a.end() + b.lead()); break;
      case RelationKind::kSame: {
        const double s = std::max(a.start, b.start);
        changed |= pushTo(a.start, s);
        changed |= pushTo(b.start, s);
        break;
      }
      case RelationKind::kExclusive: {
        const bool overlap = a.start - a.lead() < b.end() && b.start - b.lead() < a.end();
        if (!overlap) break;
        TaskletInstance& later = a.start <= b.start ? b : a;
        const TaskletInstance& earlier = a.start <= b.start ? a : b;
        changed |= pushTo(later.start, earlier.end() + later.lead());
        break;
      }
    }
  }
  return changed;
}

}  // namespace

void schedule(const Task& task, std::map<std::string, TaskletInstance>& all) {
  equalDurations(task, all);
  for (auto& [id, i] : all) i.start = 0.0;
  for (int iteration = 0; iteration < 10000; ++iteration) {
    const bool a = trackOrder(task, all);
    const bool b = relationOrder(task, all);
    if (!a && !b) return;
  }
  throw Refusal("the relations of the task cannot be met together (scheduling did not settle)");
}

bool slowDownAt(Context& c, const JointSpeedRefusal& e, std::map<std::string, double>& stretch) {
  const TrackDef* track = c.task.track(e.track());
  if (!track) return false;
  for (const TaskletDef& d : track->tasklets) {
    TaskletInstance& i = c.done.at(d.id.str());
    const bool in_lead = !i.lead_in.empty() && e.tMid() >= i.start - i.lead() && e.tMid() <= i.start;
    const bool in_main = !i.main.empty() && e.tMid() >= i.start && e.tMid() <= i.end();
    if (!in_lead && !in_main) continue;
    Piece& piece = in_main ? i.main : i.lead_in;
    const std::string key = d.id.str() + (in_main ? "" : "/lead");
    double& total = stretch.try_emplace(key, 1.0).first->second;
    double factor = e.ratio() * (1.0 + c.settings.slowdown_margin);
    if (total * factor > c.settings.max_slowdown) factor = e.firstRatio() * (1.0 + c.settings.slowdown_margin);
    if (total * factor > c.settings.max_slowdown) return false;
    total *= factor;
    piece.scaleTime(factor);
    if (in_main && c.fluids)
      for (FluidInstance& f : *c.fluids)
        if (f.id == d.id) f.stretch *= factor;
    return true;
  }
  return false;
}

namespace {

// The pieces of one track on the output time axis.
struct Timed {
  double begin = 0.0;
  const Piece* piece = nullptr;
};

std::vector<Timed> timeline(const TrackDef& t, const std::map<std::string, TaskletInstance>& all) {
  std::vector<Timed> out;
  for (const TaskletDef& d : t.tasklets) {
    const TaskletInstance& i = all.at(d.id.str());
    if (!i.lead_in.empty()) out.push_back({i.start - i.lead(), &i.lead_in});
    if (!i.main.empty()) out.push_back({i.start, &i.main});
  }
  return out;
}

io::TrajectorySample sampleOf(double t, const Waypoint& w) {
  io::TrajectorySample s;
  s.t = t;
  s.position = w.p;
  s.orientation = w.q.normalized();
  s.grip = w.grip;
  s.force = w.f;
  return s;
}

}  // namespace

io::Recording sampleTracks(const Task& task, const std::map<int, TrackState>& initial,
                           const std::map<std::string, TaskletInstance>& all, double cycle_s) {
  double end = 0.0;
  for (const auto& [id, i] : all) end = std::max(end, i.end());
  const auto n = static_cast<std::size_t>(std::ceil(end / cycle_s - 1e-9)) + 1;
  io::Recording rec;
  for (const TrackDef& t : task.tracks) {
    const std::vector<Timed> pieces = timeline(t, all);
    const TrackState& s0 = initial.at(t.id);
    Waypoint hold{0.0, s0.p, s0.q, s0.grip, Vec::Zero()};
    std::vector<io::TrajectorySample>& out = rec.tracks[t.id];
    out.reserve(n);
    std::size_t k = 0;  // the first piece not yet finished
    for (std::size_t i = 0; i < n; ++i) {
      const double time = static_cast<double>(i) * cycle_s;
      while (k < pieces.size() && time > pieces[k].begin + pieces[k].piece->duration()) {
        hold = pieces[k].piece->back();
        hold.f = Vec::Zero();
        ++k;
      }
      const bool inside = k < pieces.size() && time >= pieces[k].begin;
      out.push_back(sampleOf(time, inside ? pieces[k].piece->at(time - pieces[k].begin) : hold));
    }
  }
  return rec;
}

}  // namespace aramis::skill::inst
