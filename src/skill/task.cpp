#include "aramis/skill/task.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>

#include "aramis/model/json_reader.hpp"

namespace aramis::skill {

const char* toString(TaskletType t) {
  switch (t) {
    case TaskletType::kLinear: return "linear";
    case TaskletType::k2d: return "2d";
    case TaskletType::kForce: return "force";
    case TaskletType::kSync: return "sync";
    case TaskletType::kRelease: return "release";
  }
  return "?";
}

const char* toString(EventType e) {
  switch (e) {
    case EventType::kNone: return "none";
    case EventType::kCluster: return "cluster";
    case EventType::kGripOpen: return "grip_open";
    case EventType::kGripClose: return "grip_close";
    case EventType::kTurningPoint: return "turning_point";
    case EventType::kSynced: return "synced";
    case EventType::kRecordingEnd: return "recording_end";
    case EventType::kDeparture: return "departure";
  }
  return "?";
}

const char* toString(GripRule g) {
  switch (g) {
    case GripRule::kHeld: return "held";
    case GripRule::kAny: return "any";
    case GripRule::kEndsClosed: return "ends_closed";
    case GripRule::kEndsOpen: return "ends_open";
  }
  return "?";
}

std::string Relation::str() const {
  const char* op = kind == RelationKind::kBefore ? " < " : kind == RelationKind::kSame ? " = " : " != ";
  return a.str() + op + b.str();
}

const TrackDef* Task::track(int id) const {
  for (const TrackDef& t : tracks)
    if (t.id == id) return &t;
  return nullptr;
}

const TaskletDef* Task::tasklet(const TaskletRef& ref) const {
  const TrackDef* t = track(ref.track);
  if (!t || ref.index < 1 || ref.index > static_cast<int>(t->tasklets.size())) return nullptr;
  return &t->tasklets[static_cast<std::size_t>(ref.index - 1)];
}

const TrackDef& Task::trackAt(int id) const {
  const TrackDef* t = track(id);
  if (t == nullptr) throw std::out_of_range("task '" + name + "' has no track " + std::to_string(id));
  return *t;
}

const TaskletDef& Task::taskletAt(const TaskletRef& ref) const {
  const TaskletDef* d = tasklet(ref);
  if (d == nullptr)
    throw std::out_of_range("task '" + name + "' has no tasklet " + std::to_string(ref.track) + "." +
                            std::to_string(ref.index));
  return *d;
}

namespace {

TaskletRef parseRef(const model::JsonReader& r, const std::string& text) {
  const auto dot = text.find('.');
  TaskletRef ref;
  if (dot == std::string::npos || !model::parseCanonicalInt(text.substr(0, dot), ref.track) ||
      !model::parseCanonicalInt(text.substr(dot + 1), ref.index)) {
    r.fail("'" + text + "' is not a tasklet id of the form TRACK.INDEX (e.g. \"1.3\")");
  }
  return ref;
}

TaskletType parseType(const model::JsonReader& r, const std::string& s) {
  static const std::map<std::string, TaskletType> types = {{"linear", TaskletType::kLinear},
                                                           {"2d", TaskletType::k2d},
                                                           {"force", TaskletType::kForce},
                                                           {"sync", TaskletType::kSync},
                                                           {"release", TaskletType::kRelease}};
  const auto it = types.find(s);
  if (it == types.end()) r.fail("unknown tasklet type '" + s + "' (known: linear, 2d, force, sync, release)");
  return it->second;
}

EventType parseEventName(const model::JsonReader& end) {
  static const std::map<std::string, EventType> events = {{"none", EventType::kNone},
                                                          {"cluster", EventType::kCluster},
                                                          {"grip_open", EventType::kGripOpen},
                                                          {"grip_close", EventType::kGripClose},
                                                          {"turning_point", EventType::kTurningPoint},
                                                          {"recording_end", EventType::kRecordingEnd},
                                                          {"departure", EventType::kDeparture}};
  const std::string name = end.raw().get<std::string>();
  const auto it = events.find(name);
  if (it == events.end())
    end.fail("unknown event '" + name +
             "' (known: cluster, departure, grip_open, grip_close, turning_point, recording_end, none, "
             "{\"synced\": id})");
  return it->second;
}

void parseEnd(const model::JsonReader& r, TaskletDef& def) {
  const model::JsonReader end = r.child("end");
  if (end.raw().is_object()) {
    if (!end.has("synced")) end.fail("an end object must be {\"synced\": \"TRACK.INDEX\"}");
    def.end = EventType::kSynced;
    const model::JsonReader ref = end.child("synced");
    if (!ref.raw().is_string()) ref.fail("expected a tasklet id string");
    def.end_ref = parseRef(ref, ref.raw().get<std::string>());
    return;
  }
  if (!end.raw().is_string()) end.fail("expected an event name or {\"synced\": ...}");
  def.end = parseEventName(end);
}

// "min_hold_s": S (grip ends only) and "waits_for": {"track": N, "event": E, "within_s": S} (task.md).
void parseHoldAndWait(const model::JsonReader& r, TaskletDef& def) {
  def.min_hold_s = r.numberIn("min_hold_s", 0.0, 0.0, 60.0);
  if (def.min_hold_s > 0.0 && def.end != EventType::kGripOpen && def.end != EventType::kGripClose)
    r.child("min_hold_s").fail("only a grip_open or grip_close end is held");
  if (!r.has("waits_for")) return;
  const model::JsonReader w = r.child("waits_for");
  if (!w.raw().is_object()) w.fail("expected {\"track\": N, \"event\": \"grip_close\", \"within_s\": S}");
  for (const auto& [key, value] : w.raw().items())
    if (key != "track" && key != "event" && key != "within_s")
      w.fail("unknown key '" + key + "' (known: track, event, within_s)");
  def.waits_for_track = w.integer("track");
  const model::JsonReader e = w.child("event");
  if (!e.raw().is_string()) e.fail("expected an event name");
  def.waits_for_event = parseEventName(e);
  if (def.waits_for_event != EventType::kGripOpen && def.waits_for_event != EventType::kGripClose &&
      def.waits_for_event != EventType::kDeparture && def.waits_for_event != EventType::kCluster)
    e.fail("expected grip_open, grip_close, departure or cluster");
  def.waits_for_s = w.numberIn("within_s", 1.0, 0.0, 60.0);
  if (def.end == EventType::kSynced || def.end == EventType::kRecordingEnd || def.end == EventType::kNone)
    w.fail("a synced, recording_end or none end does not wait");
}

GripRule parseGripRule(const model::JsonReader& r) {
  static const std::map<std::string, GripRule> rules = {{"held", GripRule::kHeld},
                                                        {"any", GripRule::kAny},
                                                        {"ends_closed", GripRule::kEndsClosed},
                                                        {"ends_open", GripRule::kEndsOpen}};
  if (!r.raw().is_string()) r.fail("expected one of held, any, ends_closed, ends_open");
  const auto it = rules.find(r.raw().get<std::string>());
  if (it == rules.end())
    r.fail("unknown grip rule '" + r.raw().get<std::string>() + "' (known: held, any, ends_closed, ends_open)");
  return it->second;
}

// "loops_around": TRACK, or {"track": TRACK, "registered": false} for a track whose frame is
// not registered to this one's (the loop is measured relative to its motion).
void parseLoopsAround(const model::JsonReader& r, TaskletDef& def) {
  if (!r.has("loops_around")) return;
  const model::JsonReader l = r.child("loops_around");
  if (l.raw().is_number()) {
    def.loops_around = l.asInteger();
    return;
  }
  if (!l.raw().is_object()) l.fail("expected a track number or {\"track\": N, \"registered\": false}");
  for (const auto& [key, value] : l.raw().items())
    if (key != "track" && key != "registered") l.fail("unknown key '" + key + "' (known: track, registered)");
  def.loops_around = l.integer("track");
  def.loops_registered = l.boolean("registered", def.loops_registered);
}

// "initial": {"grip": G, "lead_in": {"label", "doc", "min_duration_s"}}: the optional reach into
// the initial state, primitive TRACK.0 (task.md "Lead-in").
std::optional<TaskletDef> parseLeadIn(const model::JsonReader& initial, const TrackDef& t) {
  for (const auto& [key, value] : initial.raw().items())
    if (key != "grip" && key != "lead_in") initial.fail("unknown key '" + key + "' (known: grip, lead_in)");
  if (!initial.has("lead_in")) return std::nullopt;
  const model::JsonReader r = initial.child("lead_in");
  if (!r.raw().is_object()) r.fail("expected an object {\"label\", \"doc\", \"min_duration_s\"}");
  for (const auto& [key, value] : r.raw().items())
    if (key != "label" && key != "doc" && key != "min_duration_s")
      r.fail("unknown key '" + key + "' (known: label, doc, min_duration_s)");
  TaskletDef def;
  def.id = {t.id, 0};
  def.type = TaskletType::kLinear;
  def.end = t.initial_grip ? EventType::kGripClose : EventType::kGripOpen;
  def.grip = GripRule::kAny;
  def.label = r.string("label", "lead_in");
  def.doc = r.string("doc", "");
  def.min_duration_s = r.numberIn("min_duration_s", 0.1, 0.0, 3600.0);
  return def;
}

TaskletDef parseTasklet(const model::JsonReader& r, int track, int index) {
  TaskletDef def;
  const std::string id = r.string("id");
  def.id = parseRef(r.child("id"), id);
  if (def.id.track != track || def.id.index != index)
    r.child("id").fail("tasklet '" + id + "' must be numbered " + std::to_string(track) + "." + std::to_string(index) +
                       " (track, then position in the track)");
  def.type = parseType(r.child("type"), r.string("type"));
  parseEnd(r, def);
  if (r.has("partner")) {
    const model::JsonReader p = r.child("partner");
    if (!p.raw().is_string()) p.fail("expected a tasklet id string");
    def.partner = parseRef(p, p.raw().get<std::string>());
  }
  def.min_duration_s = r.number("min_duration_s", 0.1);
  def.min_loops = r.number("min_loops", 0.0);
  parseLoopsAround(r, def);
  if (r.has("grip")) def.grip = parseGripRule(r.child("grip"));
  def.stop_force_n = r.number("stop_force_n", 0.0);
  def.doc = r.string("doc", "");
  def.label = r.string("label", "");
  if (def.min_duration_s < 0.0) r.child("min_duration_s").fail("must not be negative");
  def.until_departure_s = r.number("until_departure_s", 0.0);
  if (def.until_departure_s < 0.0) r.child("until_departure_s").fail("must not be negative");
  parseHoldAndWait(r, def);
  return def;
}

// The cluster keys of the multi-radius detection (docs/formats/task.md); the result must not hinge on them.
void parseClusterChoices(const model::JsonReader& r, Thresholds& t) {
  t.cluster_levels = r.integer("cluster_levels", t.cluster_levels);
  if (t.cluster_levels < 1 || t.cluster_levels > 8) r.child("cluster_levels").fail("must be 1 .. 8");
  const std::string ref = r.string("cluster_reference", "centroid");
  if (ref == "centroid")
    t.cluster_reference = ClusterReference::kCentroid;
  else if (ref == "first_sample")
    t.cluster_reference = ClusterReference::kFirstSample;
  else
    r.child("cluster_reference").fail("expected \"centroid\" or \"first_sample\", got \"" + ref + "\"");
}

void parseThresholds(const model::JsonReader& r, Thresholds& t) {
  if (!r.raw().is_object()) r.fail("expected an object");
  static const std::set<std::string> known = {"cluster_radius_mm",
                                              "cluster_min_s",
                                              "turn_runs",
                                              "turn_disturbances",
                                              "turn_step_mm",
                                              "turn_epsilon_rad",
                                              "tremor_sigma_s",
                                              "resample_dt_s",
                                              "grip_level",
                                              "plane_rms_mm",
                                              "linear_max_deviation",
                                              "sync_tolerance_s",
                                              "before_tolerance_s",
                                              "initial_hold_s",
                                              "resample_points",
                                              "cluster_levels",
                                              "cluster_reference",
                                              "turn_prominence_rad",
                                              "retry"};
  for (const auto& [key, value] : r.raw().items())
    if (!known.count(key)) r.fail("unknown threshold '" + key + "'");
  // Ranges (docs/formats/task.md): wide enough for any recording of a surgical task, narrow enough that no
  // value asks for unbounded time or memory (a step of 1e-6 mm, a resampling at 1e-12 s).
  auto in = [&](const char* key, double& v, double lo, double hi) { v = r.numberIn(key, v, lo, hi); };
  in("cluster_radius_mm", t.cluster_radius_mm, 0.01, 100.0);
  in("cluster_min_s", t.cluster_min_s, 0.001, 10.0);
  in("turn_step_mm", t.turn_step_mm, 0.01, 100.0);
  in("turn_epsilon_rad", t.turn_epsilon_rad, 1e-6, 3.15);
  in("turn_prominence_rad", t.turn_prominence_rad, 1e-3, 3.15);
  in("tremor_sigma_s", t.tremor_sigma_s, 1e-4, 2.0);
  in("resample_dt_s", t.resample_dt_s, 1e-4, 0.05);
  in("grip_level", t.grip_level, 1e-3, 1.0);
  in("plane_rms_mm", t.plane_rms_mm, 1e-3, 100.0);
  in("linear_max_deviation", t.linear_max_deviation, 1e-4, 10.0);
  in("sync_tolerance_s", t.sync_tolerance_s, 1e-4, 60.0);
  in("before_tolerance_s", t.before_tolerance_s, -60.0, 60.0);
  in("initial_hold_s", t.initial_hold_s, 0.0, 60.0);
  t.turn_runs = r.integer("turn_runs", t.turn_runs);
  t.turn_disturbances = r.integer("turn_disturbances", t.turn_disturbances);
  t.resample_points = r.integer("resample_points", t.resample_points);
  if (t.turn_runs < 2 || t.turn_runs > 1000) r.child("turn_runs").fail("must be 2 .. 1000");
  if (t.turn_disturbances < 0 || t.turn_disturbances > 1000) r.child("turn_disturbances").fail("must be 0 .. 1000");
  if (t.resample_points < 8 || t.resample_points > 100000) r.child("resample_points").fail("must be 8 .. 100000");
  parseClusterChoices(r, t);
}

// thresholds.retry: each element changes some keys of the task's thresholds; retries do not nest.
void parseRetries(const model::JsonReader& thresholds, Task& task) {
  if (!thresholds.has("retry")) return;
  const model::JsonReader list = thresholds.child("retry");
  if (!list.raw().is_array()) list.fail("expected an array of threshold objects");
  if (list.size() > 32) list.fail("at most 32 retries");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const model::JsonReader r = list.element(i);
    if (r.has("retry")) r.child("retry").fail("retries do not nest");
    Thresholds t = task.thresholds;
    parseThresholds(r, t);
    task.retries.push_back(t);
  }
}

// Nodes: the start and end instants of every tasklet. Equal instants are merged
// ('=' relations, synced ends); edges order them (a tasklet lasts > 0, the next one on
// its track starts at or after its end, '<' puts an end before a start). Every cycle
// contains a tasklet's own start->end edge, so any cycle is a contradiction.
class PrecedenceCheck {
 public:
  explicit PrecedenceCheck(const Task& task) : task_(task) {
    for (const TrackDef& t : task.tracks)
      for (const TaskletDef& d : t.tasklets) {
        ids_.push_back(d.id);
        parent_.push_back(static_cast<int>(parent_.size()));
        parent_.push_back(static_cast<int>(parent_.size()));
      }
  }

  void run(const model::JsonReader& where) {
    for (const TrackDef& t : task_.tracks)
      for (const TaskletDef& d : t.tasklets)
        if (d.end_ref) unite(end(d.id), end(*d.end_ref));
    for (const Relation& r : task_.relations)
      if (r.kind == RelationKind::kSame) {
        unite(start(r.a), start(r.b));
        unite(end(r.a), end(r.b));
      }
    std::map<int, std::vector<std::pair<int, std::string>>> edges;
    for (const TaskletRef& id : ids_) {
      if (find(start(id)) == find(end(id)))
        where.fail("tasklet " + id.str() +
                   " would start and end at the same instant (its synced end or '=' relations tie them)");
      edges[find(start(id))].push_back({find(end(id)), id.str()});
    }
    for (const TrackDef& t : task_.tracks)  // a pause may follow a tasklet (eq. 5.11): end <= next start
      for (std::size_t i = 1; i < t.tasklets.size(); ++i)
        edges[find(end(t.tasklets[i - 1].id))].push_back(
            {find(start(t.tasklets[i].id)), t.tasklets[i - 1].id.str() + " then " + t.tasklets[i].id.str()});
    for (const Relation& r : task_.relations) {
      if (r.kind == RelationKind::kBefore) edges[find(end(r.a))].push_back({find(start(r.b)), r.str()});
      if (r.kind == RelationKind::kExclusive && find(start(r.a)) == find(start(r.b)))
        where.fail("relation " + r.str() + " contradicts the task: both tasklets start at the same instant");
    }
    std::map<int, int> state;
    std::vector<std::string> path;
    std::function<void(int)> visit = [&](int n) {
      state[n] = 1;
      for (const auto& [next, label] : edges[n]) {
        path.push_back(label);
        if (state[next] == 1) {
          std::string cycle;
          for (const std::string& p : path) cycle += (cycle.empty() ? "" : " -> ") + p;
          where.fail("cyclic precedence: " + cycle + " returns to where it started");
        }
        if (state[next] == 0) visit(next);
        path.pop_back();
      }
      state[n] = 2;
    };
    for (const auto& [n, e] : edges)
      if (state[n] == 0) visit(n);
  }

 private:
  int slot(const TaskletRef& r) const {
    return 2 * static_cast<int>(std::find(ids_.begin(), ids_.end(), r) - ids_.begin());
  }
  int start(const TaskletRef& r) const { return slot(r); }
  int end(const TaskletRef& r) const { return slot(r) + 1; }
  int find(int n) {
    while (parent_[static_cast<std::size_t>(n)] != n) n = parent_[static_cast<std::size_t>(n)];
    return n;
  }
  void unite(int a, int b) { parent_[static_cast<std::size_t>(find(a))] = find(b); }

  const Task& task_;
  std::vector<TaskletRef> ids_;
  std::vector<int> parent_;
};

void checkReferences(const Task& task, const model::JsonReader& root) {
  for (std::size_t ti = 0; ti < task.tracks.size(); ++ti) {
    const TrackDef& t = task.tracks[ti];
    for (std::size_t k = 0; k < t.tasklets.size(); ++k) {
      const TaskletDef& d = t.tasklets[k];
      const model::JsonReader r = root.child("tracks").element(ti).child("tasklets").element(k);
      if (d.end_ref) {
        const TaskletDef* ref = task.tasklet(*d.end_ref);
        if (!ref) r.child("end").fail("synced event of unknown tasklet " + d.end_ref->str());
        if (ref->id.track == d.id.track) r.child("end").fail("a synced event must come from another track");
      }
      if (d.type == TaskletType::kSync) {
        if (!d.partner) r.fail("sync tasklet " + d.id.str() + " needs a \"partner\": the 2d tasklet it follows");
        const TaskletDef* p = task.tasklet(*d.partner);
        if (!p) r.child("partner").fail("unknown partner tasklet " + d.partner->str());
        if (p->type != TaskletType::k2d)
          r.child("partner").fail("partner " + d.partner->str() + " of sync tasklet " + d.id.str() + " is " +
                                  toString(p->type) + ", not a 2d tasklet");
      } else if (d.partner) {
        r.child("partner").fail("only sync tasklets take a partner");
      }
      if (t.learned && d.type == TaskletType::kRelease)
        r.child("type").fail("release tasklets are programmed only (put them on a track with \"learned\": false)");
      if (t.learned && d.end == EventType::kNone) r.child("end").fail("a learned tasklet needs a delimiting end event");
      if (d.min_loops > 0.0 && !task.track(d.loops_around))
        r.child("loops_around").fail("unknown track " + std::to_string(d.loops_around));
      if (d.waits_for_track != 0) {
        const TrackDef* other = task.track(d.waits_for_track);
        if (!other || !other->learned || d.waits_for_track == d.id.track)
          r.child("waits_for")
              .child("track")
              .fail("expected another learned track of the task, got " + std::to_string(d.waits_for_track));
      }
    }
  }
  for (std::size_t i = 0; i < task.relations.size(); ++i) {
    const Relation& rel = task.relations[i];
    const model::JsonReader r = root.child("relations").element(i);
    if (!task.tasklet(rel.a)) r.fail("relation " + rel.str() + ": unknown tasklet " + rel.a.str());
    if (!task.tasklet(rel.b)) r.fail("relation " + rel.str() + ": unknown tasklet " + rel.b.str());
    if (rel.a.track == rel.b.track) r.fail("relation " + rel.str() + " must relate tasklets of different tracks");
  }
}

}  // namespace

Task parseTask(const nlohmann::json& doc, const std::string& source) {
  const nlohmann::json expanded = expandTask(doc, source);
  const model::JsonReader root(expanded, source);
  root.expectSchema("aramis.task/1");
  Task task;
  task.source = source;
  task.name = root.string("name");
  task.description = root.string("description", "");
  if (root.has("thresholds")) {
    parseThresholds(root.child("thresholds"), task.thresholds);
    parseRetries(root.child("thresholds"), task);
  }
  const model::JsonReader tracks = root.child("tracks");
  if (tracks.size() == 0) tracks.fail("a task needs at least one track");
  std::set<int> seen;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const model::JsonReader tr = tracks.element(i);
    TrackDef t;
    t.id = tr.integer("track");
    if (t.id < 1 || t.id > 4) tr.child("track").fail("track must be 1..4 (docs/formats/trajectory.md)");
    if (!seen.insert(t.id).second) tr.child("track").fail("track " + std::to_string(t.id) + " is defined twice");
    t.name = tr.string("name", "");
    t.learned = tr.boolean("learned", true);
    t.initial_grip = tr.child("initial").integer("grip");
    if (t.initial_grip != 0 && t.initial_grip != 1) tr.child("initial").child("grip").fail("must be 0 or 1");
    t.lead_in = parseLeadIn(tr.child("initial"), t);
    const model::JsonReader list = tr.child("tasklets");
    if (list.size() == 0) list.fail("a track needs at least one tasklet");
    for (std::size_t k = 0; k < list.size(); ++k)
      t.tasklets.push_back(parseTasklet(list.element(k), t.id, static_cast<int>(k) + 1));
    task.tracks.push_back(std::move(t));
  }
  if (root.has("relations")) {
    const model::JsonReader rels = root.child("relations");
    for (std::size_t i = 0; i < rels.size(); ++i) {
      const model::JsonReader r = rels.element(i);
      if (r.size() != 3) r.fail("a relation is [\"A\", \"<\"|\"=\"|\"!=\", \"B\"]");
      const auto& raw = r.raw();
      if (!raw[0].is_string() || !raw[1].is_string() || !raw[2].is_string()) r.fail("relation entries are strings");
      Relation rel;
      rel.a = parseRef(r.element(0), raw[0].get<std::string>());
      rel.b = parseRef(r.element(2), raw[2].get<std::string>());
      const std::string op = raw[1].get<std::string>();
      if (op == "<")
        rel.kind = RelationKind::kBefore;
      else if (op == "=")
        rel.kind = RelationKind::kSame;
      else if (op == "!=")
        rel.kind = RelationKind::kExclusive;
      else
        r.element(1).fail("unknown relation '" + op + "' (known: <, =, !=)");
      task.relations.push_back(rel);
    }
  }
  checkReferences(task, root);
  PrecedenceCheck(task).run(root.has("relations") ? root.child("relations") : root);
  return task;
}

Task loadTask(const std::filesystem::path& file) {
  const model::JsonReader r = model::JsonReader::fromFile(file);
  return parseTask(r.raw(), file.string());
}

Task loadTaskNamed(const std::string& name_or_path) { return loadTask(model::resolveModel("tasks", name_or_path)); }

}  // namespace aramis::skill
