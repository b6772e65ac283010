#pragma once
// aramis::storage::Store: the one API over the recording and knowledge-base
// store (thesis 3.4.1, 3.4.5, 5.7.3), with an SQLite and a MySQL/MariaDB back
// end selected by the URL of docs/formats/database.md (store_url.hpp). Opening applies the
// schema migrations of sql/ and refuses a store of a newer or foreign schema.
// Every statement is prepared and parameterized. Each write method is one
// transaction: it lands whole or not at all. Errors are StoreError.
// docs/storage.md, docs/formats/database.md.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aramis/io/trajectory_csv.hpp"
#include "aramis/io/utf8.hpp"
#include "aramis/storage/store_error.hpp"
#include "aramis/storage/store_url.hpp"

namespace aramis::storage {

using Id = std::int64_t;

// ---- trajectories (imported demonstration CSVs, format 1) ----
struct TrajectoryInfo {
  Id id = 0;
  std::string name;
  std::int64_t rows = 0;
  double created = 0.0;  // unix time, s
};

// ---- key-frame plans (format 5 JSON text) ----
struct KeyFramePlanRecord {
  Id id = 0;
  std::string name;
  int track = 0;
  std::string json;  // empty in listings
};

// ---- knowledge base ----
// Names in the store are UTF-8 (both back ends store utf8mb4 text): io/utf8.hpp checks them.
using io::firstInvalidUtf8;
using io::validUtf8;
// A primitive's type is the name of the tasklet type it fills (skill::TaskletType, docs/formats/task.md); the
// store keeps the four the schema allows (linear, 2d, force, sync) and refuses others with StoreError(kBadInput).
bool storablePrimitiveType(const std::string& name);

struct PrimitiveRecord {
  int track = 0;
  int index = 0;                // 1-based per track; 0 a lead-in (docs/formats/task.md "Lead-in")
  std::string type = "linear";  // the tasklet type's name: storablePrimitiveType
  double t0 = 0.0, t1 = 0.0;    // in the trajectory's own time base
  std::string features_json;    // extracted features, JSON text
};

struct DemonstrationRecord {
  Id id = 0;                    // set by saveDemonstration / loadKnowledge
  Id trajectory_id = 0;         // either the id ...
  std::string trajectory_name;  // ... or the name of an imported trajectory (the newest of that name)
  std::string task_name;
  bool accepted = true;
  std::vector<PrimitiveRecord> primitives;
};

struct KnowledgeEntry {
  Id demonstration_id = 0;
  Id trajectory_id = 0;
  std::string task_name;
  bool accepted = false;
  std::int64_t primitives = 0;
};

// ---- instantiated skills ----
struct SkillRecord {
  Id id = 0;
  std::string task_name;
  std::string scene_json;   // SCENE.json of docs/formats/scene.md
  std::string result_json;  // the instantiation's summary (primitives, timing, ...)
  double created = 0.0;
};

// ---- sessions, samples and events of the recorder ----
struct SessionInfo {
  Id id = 0;
  std::string name, setup, program, operator_name;
  double started = 0.0;          // unix time, s
  std::optional<double> ended;   // unset while running
  std::int64_t samples = 0;      // in listings
  std::string tags_json = "{}";  // a JSON object: the run's study, subject, task, condition, ... (schema 2)
};

// One recorded sample of one track (thesis 3.4.1: postures, joints, forces,
// switch states, current-activity annotation). (session, track, seq) is unique;
// inserting a sample again is a no-op, which makes the recorder's retries safe.
struct SampleRow {
  int track = 0;
  std::int64_t seq = 0;                    // per-track sequence number, from 0
  double t = 0.0;                          // s since the session start
  double pose[7] = {0, 0, 0, 1, 0, 0, 0};  // x, y, z (mm), qw, qx, qy, qz
  bool has_joints = false;
  double joints[6] = {0, 0, 0, 0, 0, 0};  // rad; NULL in the store when !has_joints
  // The instrument's servo joints as measured (hal::InstrumentServos order: shaft roll, wrist, finger 1, finger 2;
  // rad); NULL in the store when !has_instrument (schema 3, docs/formats/database.md).
  bool has_instrument = false;
  double instrument[4] = {0, 0, 0, 0};
  double grip = 0.0;
  double force[3] = {0, 0, 0};  // N
  std::uint32_t pedals = 0;     // bit i = pedal i pressed
  std::uint32_t switches = 0;   // bit i = switch i on
  std::int32_t activity = 0;    // current-activity annotation (0 = none)
};

struct EventRecord {
  Id id = 0;
  int track = 0;
  double t = 0.0;
  std::string kind;  // e.g. "grip-closed", "force-threshold", "pedal"
  std::string data_json;
};

class Store {
 public:
  virtual ~Store() = default;
  Store() = default;
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  virtual std::string url() const = 0;  // masked
  virtual int schemaVersion() const = 0;

  // trajectories
  virtual Id importTrajectory(const std::string& name, const io::Recording& recording) = 0;
  virtual io::Recording loadTrajectory(Id id) = 0;
  virtual std::vector<TrajectoryInfo> listTrajectories() = 0;
  virtual std::optional<Id> findTrajectory(const std::string& name) = 0;  // newest of that name

  // key-frame plans
  virtual Id saveKeyframePlan(const std::string& name, int track, const std::string& json) = 0;
  virtual KeyFramePlanRecord loadKeyframePlan(Id id) = 0;
  virtual std::vector<KeyFramePlanRecord> listKeyframePlans() = 0;

  // tasks (saving a name again replaces its text)
  virtual void saveTask(const std::string& name, const std::string& json) = 0;
  virtual std::string loadTask(const std::string& name) = 0;
  virtual std::vector<std::string> listTasks() = 0;

  // knowledge base: the demonstration and all its primitives in one transaction
  virtual Id saveDemonstration(const DemonstrationRecord& record) = 0;
  virtual std::vector<DemonstrationRecord> loadKnowledge(const std::string& task_name) = 0;
  virtual std::vector<KnowledgeEntry> listKnowledge() = 0;

  // instantiated skills
  virtual Id saveSkill(const SkillRecord& record) = 0;
  virtual SkillRecord loadSkill(Id id) = 0;
  virtual std::vector<SkillRecord> listSkills() = 0;  // without scene and result text

  // sessions, samples and events (the recorder)
  virtual Id startSession(const SessionInfo& info) = 0;
  virtual void endSession(Id session, double ended) = 0;
  virtual std::vector<SessionInfo> listSessions() = 0;
  // Replaces a session's tags (a JSON object of UTF-8 text, else kBadInput; an unknown session is kNotFound).
  virtual void setSessionTags(Id session, const std::string& tags_json) = 0;
  // Inserts the rows in one transaction; rows already stored are skipped.
  virtual void insertSamples(Id session, const SampleRow* rows, std::size_t count) = 0;
  virtual std::vector<SampleRow> loadSamples(Id session, int track) = 0;
  virtual std::int64_t countSamples(Id session) = 0;
  virtual Id saveEvent(Id session, const EventRecord& event) = 0;
  virtual std::vector<EventRecord> loadEvents(Id session) = 0;
};

// Opens (and creates or migrates) the store named by a URL of docs/formats/database.md.
std::unique_ptr<Store> openStore(const std::string& url);
std::unique_ptr<Store> openStore(const StoreUrl& url);

// The newest schema version this build knows (the highest sql/NNN_ file).
int latestSchemaVersion();

}  // namespace aramis::storage
