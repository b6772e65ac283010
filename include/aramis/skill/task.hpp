#pragma once
// Task patterns of thesis 5.5/5.6 (eq. 5.4): tracks of tasklets, each delimited by an
// end event, relations between tasklets of different tracks, the initial condition
// and the thresholds of event detection and checking. Loaded from JSON files
// (schema aramis.task/1, docs/formats/task.md); a self-contradictory task is refused
// with a ConfigError naming the file and the element.
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

namespace aramis::skill {

enum class TaskletType { kLinear, k2d, kForce, kSync, kRelease };
enum class EventType { kNone, kCluster, kGripOpen, kGripClose, kTurningPoint, kSynced, kRecordingEnd, kDeparture };
// What a tasklet requires of its gripper (task.md `grip`): the state at its start held
// (the default), nothing, or closed / open at its end (a grasp or release somewhere inside).
enum class GripRule { kHeld, kAny, kEndsClosed, kEndsOpen };

const char* toString(TaskletType t);
const char* toString(EventType e);
const char* toString(GripRule g);

// "track.index", e.g. 1.3 = third tasklet of track 1.
struct TaskletRef {
  int track = 0;
  int index = 0;
  std::string str() const { return std::to_string(track) + "." + std::to_string(index); }
  bool operator==(const TaskletRef&) const = default;
  bool operator<(const TaskletRef& o) const { return track != o.track ? track < o.track : index < o.index; }
};

struct TaskletDef {
  TaskletRef id;
  TaskletType type = TaskletType::kLinear;
  EventType end = EventType::kNone;
  std::optional<TaskletRef> end_ref;  // kSynced: the tasklet whose end is copied to this track
  std::optional<TaskletRef> partner;  // kSync: the 2d tasklet this one follows
  double min_duration_s = 0.0;        // plausibility: shorter candidates are refused
  double min_loops = 0.0;             // 2d: winding number around `loops_around` (0: not checked)
  int loops_around = 0;               // track whose tip the loops are counted around
  bool loops_registered = true;       // false: around the other track's motion, not its position
  GripRule grip = GripRule::kHeld;    // what the gripper must do during the tasklet
  double until_departure_s = 0.0;     // > 0: end where the tip leaves the rest its end event lies in
  double min_hold_s = 0.0;            // grip_open/grip_close ends: the new state must last this long (0: off)
  // waits_for (task.md): where track `waits_for_track` has a `waits_for_event` within `waits_for_s` after
  // this tasklet's end event, the tasklet ends at the last such event (the gesture needs the other hand too).
  int waits_for_track = 0;  // 0: off
  EventType waits_for_event = EventType::kNone;
  double waits_for_s = 0.0;
  double stop_force_n = 0.0;  // programmed force tasklets
  std::string doc;
  std::string label;  // optional name; copies of a repeated tasklet are LABEL#K
};

struct TrackDef {
  int id = 0;
  std::string name;
  bool learned = true;   // false: programmed (scaffolding), not decomposed from demonstrations
  int initial_grip = 0;  // initial condition Theta_0: 0 open, 1 closed
  // initial.lead_in (task.md "Lead-in"): a demonstration in which this track starts outside its
  // initial grip state reaches into it first; that reach is learnt as primitive TRACK.0 (linear,
  // ending where the gripper first takes the state). Absent: the time before is cut, as always.
  std::optional<TaskletDef> lead_in;
  std::vector<TaskletDef> tasklets;
};

enum class RelationKind { kBefore, kSame, kExclusive };  // <, =, != of eq. 5.4
struct Relation {
  TaskletRef a, b;
  RelationKind kind = RelationKind::kBefore;
  std::string str() const;
};

// Detection and checking thresholds (thesis 5.7.1 defaults), in time and distance units.
enum class ClusterReference { kCentroid, kFirstSample };  // the point a cluster window's radius is measured from

struct Thresholds {
  double cluster_radius_mm = 1.5;
  double cluster_min_s = 0.2;
  int cluster_levels = 4;  // radii cluster_radius_mm / 2^k searched (events.hpp movementClusters)
  ClusterReference cluster_reference = ClusterReference::kCentroid;
  int turn_runs = 10;
  int turn_disturbances = 3;
  double turn_step_mm = 1.0;           // arc-length resampling step of the turning-point search
  double turn_epsilon_rad = 0.002;     // angle changes smaller than this count as disturbances
  double turn_prominence_rad = 0.35;   // a sharp turn stands out by this much within turn_runs steps each side
  double tremor_sigma_s = 0.06;        // Gaussian low-pass against 8-12 Hz tremor
  double resample_dt_s = 0.01;         // internal uniform time grid
  double grip_level = 0.5;             // grip above: closed
  double plane_rms_mm = 2.0;           // 2d primitives: plane-fit RMS above rejects
  double linear_max_deviation = 0.35;  // linear/force: RMS distance from the chord / max(chord, 10 mm)
  double sync_tolerance_s = 0.5;       // '=' relations: end times agree within
  double before_tolerance_s = 0.1;     // '<' relations: slack
  double initial_hold_s = 0.2;         // initial condition must hold this long
  int resample_points = 64;            // 2d/sync primitives are stored with this many points
};

struct Task {
  std::string name;
  std::string source;  // file it was read from
  std::string description;
  std::vector<TrackDef> tracks;
  std::vector<Relation> relations;
  Thresholds thresholds;
  // `thresholds.retry` (docs/formats/task.md "Retries"): further threshold sets, each the task's thresholds with
  // some keys changed, tried in order when a demonstration is rejected with `thresholds` (learnDemonstration).
  std::vector<Thresholds> retries;

  const TrackDef* track(int id) const;
  const TaskletDef* tasklet(const TaskletRef& ref) const;
  // The same for an id the caller knows is defined (a parsed task's own ids): std::out_of_range otherwise.
  const TrackDef& trackAt(int id) const;
  const TaskletDef& taskletAt(const TaskletRef& ref) const;
};

// Expands `repeat` blocks and resolves labels (docs/formats/task.md "Repeats and labels")
// into the plain form: every tasklet numbered, every reference a TRACK.INDEX id, relations
// on repeated tasklets one per copy. A document without either is returned unchanged.
nlohmann::json expandTask(const nlohmann::json& doc, const std::string& source);
// Parses and checks a task (after expandTask); `source` prefixes error messages. Throws ConfigError.
Task parseTask(const nlohmann::json& doc, const std::string& source);
Task loadTask(const std::filesystem::path& file);
// A path, or the name of a shipped task (models/tasks/NAME.json), e.g. "knot-tying".
Task loadTaskNamed(const std::string& name_or_path);

}  // namespace aramis::skill
