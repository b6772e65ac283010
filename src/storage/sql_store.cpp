// The generic Store over an SqlConnection: every SQL text here is shared by
// both back ends except the duplicate-ignoring and upsert clauses.
#include <chrono>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "aramis/storage/store.hpp"
#include "schema.hpp"
#include "sql_connection.hpp"

namespace aramis::storage {

namespace {

using Kind = StoreError::Kind;

const char* const kSampleColumns =
    "session_id, track, seq, t, x, y, z, qw, qx, qy, qz, j1, j2, j3, j4, j5, j6, grip, fx, fy, fz, pedals, "
    "switches, activity, i_roll, i_wrist, i_finger1, i_finger2";
constexpr std::size_t kSampleColumnCount = 28;
const char* const kTrajectoryRowColumns =
    "trajectory_id, row_index, track, t, x, y, z, qw, qx, qy, qz, grip, fx, fy, fz";
constexpr std::size_t kTrajectoryRowColumnCount = 15;

class SqlStore final : public Store {
 public:
  explicit SqlStore(std::unique_ptr<SqlConnection> c) : c_(std::move(c)) { version_ = migrate(*c_); }

  std::string url() const override { return c_->maskedUrl(); }
  int schemaVersion() const override { return version_; }

  // ---- trajectories ----
  Id importTrajectory(const std::string& name, const io::Recording& recording) override {
    requireName(name, "trajectory");
    const std::vector<io::TrajectoryRow> rows = io::sortedRows(recording);
    return inTransaction(*c_, [&] {
      SqlStatement& s = stmt("INSERT INTO trajectories (name, row_count, created_at) VALUES (?, ?, ?)");
      s.bindText(0, name);
      s.bindInt(1, static_cast<std::int64_t>(rows.size()));
      s.bindDouble(2, unixNow());
      s.execute();
      const Id id = s.lastInsertId();
      insertRows("trajectory_rows", kTrajectoryRowColumns, kTrajectoryRowColumnCount, "", rows.size(),
                 [&](SqlStatement& st, std::size_t i, int p) {
                   const io::TrajectorySample& x = *rows[i].sample;
                   st.bindInt(p++, id);
                   st.bindInt(p++, static_cast<std::int64_t>(i));
                   st.bindInt(p++, rows[i].track);
                   st.bindDouble(p++, x.t);
                   for (int k = 0; k < 3; ++k) st.bindDouble(p++, x.position[k]);
                   st.bindDouble(p++, x.orientation.w());
                   st.bindDouble(p++, x.orientation.x());
                   st.bindDouble(p++, x.orientation.y());
                   st.bindDouble(p++, x.orientation.z());
                   st.bindDouble(p++, x.grip);
                   for (int k = 0; k < 3; ++k) st.bindDouble(p++, x.force[k]);
                 });
      return id;
    });
  }

  io::Recording loadTrajectory(Id id) override {
    {
      SqlStatement& s = stmt("SELECT row_count FROM trajectories WHERE id = ?");
      s.bindInt(0, id);
      s.execute();
      if (!s.next()) notFound("trajectory " + std::to_string(id));
    }
    SqlStatement& s = stmt(
        "SELECT track, t, x, y, z, qw, qx, qy, qz, grip, fx, fy, fz FROM trajectory_rows WHERE trajectory_id = ? "
        "ORDER BY row_index");
    s.bindInt(0, id);
    s.execute();
    io::Recording r;
    while (s.next()) {
      io::TrajectorySample x;
      x.t = s.getDouble(1);
      x.position = Eigen::Vector3d(s.getDouble(2), s.getDouble(3), s.getDouble(4));
      x.orientation = Eigen::Quaterniond(s.getDouble(5), s.getDouble(6), s.getDouble(7), s.getDouble(8));
      x.grip = s.getDouble(9);
      x.force = Eigen::Vector3d(s.getDouble(10), s.getDouble(11), s.getDouble(12));
      r.tracks[static_cast<int>(s.getInt(0))].push_back(x);
    }
    return r;
  }

  std::vector<TrajectoryInfo> listTrajectories() override {
    SqlStatement& s = stmt("SELECT id, name, row_count, created_at FROM trajectories ORDER BY id");
    s.execute();
    std::vector<TrajectoryInfo> out;
    while (s.next()) out.push_back({s.getInt(0), s.getText(1), s.getInt(2), s.getDouble(3)});
    return out;
  }

  std::optional<Id> findTrajectory(const std::string& name) override {
    SqlStatement& s = stmt("SELECT MAX(id) FROM trajectories WHERE name = ?");
    s.bindText(0, name);
    s.execute();
    if (s.next() && !s.isNull(0)) return s.getInt(0);
    return std::nullopt;
  }

  // ---- key-frame plans ----
  Id saveKeyframePlan(const std::string& name, int track, const std::string& json) override {
    requireName(name, "key-frame plan");
    return inTransaction(*c_, [&] {
      SqlStatement& s = stmt("INSERT INTO keyframe_plans (name, track, plan_json, created_at) VALUES (?, ?, ?, ?)");
      s.bindText(0, name);
      s.bindInt(1, track);
      s.bindText(2, json);
      s.bindDouble(3, unixNow());
      s.execute();
      return s.lastInsertId();
    });
  }
  KeyFramePlanRecord loadKeyframePlan(Id id) override {
    SqlStatement& s = stmt("SELECT id, name, track, plan_json FROM keyframe_plans WHERE id = ?");
    s.bindInt(0, id);
    s.execute();
    if (!s.next()) notFound("key-frame plan " + std::to_string(id));
    return {s.getInt(0), s.getText(1), static_cast<int>(s.getInt(2)), s.getText(3)};
  }
  std::vector<KeyFramePlanRecord> listKeyframePlans() override {
    SqlStatement& s = stmt("SELECT id, name, track FROM keyframe_plans ORDER BY id");
    s.execute();
    std::vector<KeyFramePlanRecord> out;
    while (s.next()) out.push_back({s.getInt(0), s.getText(1), static_cast<int>(s.getInt(2)), {}});
    return out;
  }

  // ---- tasks ----
  void saveTask(const std::string& name, const std::string& json) override {
    requireName(name, "task");
    inTransaction(*c_, [&] {
      SqlStatement& s =
          stmt(c_->dialect() == Dialect::kSqlite
                   ? "INSERT INTO tasks (name, task_json, updated_at) VALUES (?, ?, ?) ON CONFLICT (name) "
                     "DO UPDATE SET task_json = excluded.task_json, updated_at = excluded.updated_at"
                   : "INSERT INTO tasks (name, task_json, updated_at) VALUES (?, ?, ?) ON DUPLICATE KEY "
                     "UPDATE task_json = VALUES(task_json), updated_at = VALUES(updated_at)");
      s.bindText(0, name);
      s.bindText(1, json);
      s.bindDouble(2, unixNow());
      s.execute();
    });
  }
  std::string loadTask(const std::string& name) override {
    SqlStatement& s = stmt("SELECT task_json FROM tasks WHERE name = ?");
    s.bindText(0, name);
    s.execute();
    if (!s.next()) notFound("task '" + name + "'");
    return s.getText(0);
  }
  std::vector<std::string> listTasks() override {
    SqlStatement& s = stmt("SELECT name FROM tasks ORDER BY name");
    s.execute();
    std::vector<std::string> out;
    while (s.next()) out.push_back(s.getText(0));
    return out;
  }

  // ---- knowledge base ----
  Id saveDemonstration(const DemonstrationRecord& record) override {
    requireName(record.task_name, "task");
    return inTransaction(*c_, [&] {
      const Id trajectory = resolveTrajectory(record);
      SqlStatement& s =
          stmt("INSERT INTO demonstrations (trajectory_id, task_name, accepted, created_at) VALUES (?, ?, ?, ?)");
      s.bindInt(0, trajectory);
      s.bindText(1, record.task_name);
      s.bindInt(2, record.accepted ? 1 : 0);
      s.bindDouble(3, unixNow());
      s.execute();
      const Id id = s.lastInsertId();
      SqlStatement& p = stmt(
          "INSERT INTO primitives (demonstration_id, track, idx, prim_type, t0, t1, features_json) VALUES (?, ?, ?, "
          "?, ?, ?, ?)");
      for (const PrimitiveRecord& r : record.primitives) {
        p.bindInt(0, id);
        p.bindInt(1, r.track);
        p.bindInt(2, r.index);
        if (!storablePrimitiveType(r.type))
          throw StoreError(Kind::kBadInput, "unknown primitive type '" + r.type + "' (linear, 2d, force or sync)");
        p.bindText(3, r.type);
        p.bindDouble(4, r.t0);
        p.bindDouble(5, r.t1);
        p.bindText(6, r.features_json.empty() ? "{}" : r.features_json);
        p.execute();
      }
      return id;
    });
  }

  std::vector<DemonstrationRecord> loadKnowledge(const std::string& task_name) override {
    std::vector<DemonstrationRecord> out;
    {
      SqlStatement& s = stmt(
          "SELECT d.id, d.trajectory_id, t.name, d.accepted FROM demonstrations d JOIN trajectories t ON t.id = "
          "d.trajectory_id WHERE d.task_name = ? ORDER BY d.id");
      s.bindText(0, task_name);
      s.execute();
      while (s.next()) {
        DemonstrationRecord d;
        d.id = s.getInt(0);
        d.trajectory_id = s.getInt(1);
        d.trajectory_name = s.getText(2);
        d.task_name = task_name;
        d.accepted = s.getInt(3) != 0;
        out.push_back(std::move(d));
      }
    }
    SqlStatement& p = stmt(
        "SELECT track, idx, prim_type, t0, t1, features_json FROM primitives WHERE demonstration_id = ? ORDER BY "
        "track, idx");
    for (DemonstrationRecord& d : out) {
      p.bindInt(0, d.id);
      p.execute();
      while (p.next())
        d.primitives.push_back({static_cast<int>(p.getInt(0)), static_cast<int>(p.getInt(1)), p.getText(2),
                                p.getDouble(3), p.getDouble(4), p.getText(5)});
    }
    return out;
  }

  std::vector<KnowledgeEntry> listKnowledge() override {
    SqlStatement& s = stmt(
        "SELECT d.id, d.trajectory_id, d.task_name, d.accepted, (SELECT COUNT(*) FROM primitives p WHERE "
        "p.demonstration_id = d.id) FROM demonstrations d ORDER BY d.task_name, d.id");
    s.execute();
    std::vector<KnowledgeEntry> out;
    while (s.next()) out.push_back({s.getInt(0), s.getInt(1), s.getText(2), s.getInt(3) != 0, s.getInt(4)});
    return out;
  }

  // ---- skills ----
  Id saveSkill(const SkillRecord& record) override {
    requireName(record.task_name, "task");
    return inTransaction(*c_, [&] {
      SqlStatement& s = stmt("INSERT INTO skills (task_name, scene_json, result_json, created_at) VALUES (?, ?, ?, ?)");
      s.bindText(0, record.task_name);
      s.bindText(1, record.scene_json);
      s.bindText(2, record.result_json);
      s.bindDouble(3, unixNow());
      s.execute();
      return s.lastInsertId();
    });
  }
  SkillRecord loadSkill(Id id) override {
    SqlStatement& s = stmt("SELECT id, task_name, scene_json, result_json, created_at FROM skills WHERE id = ?");
    s.bindInt(0, id);
    s.execute();
    if (!s.next()) notFound("skill " + std::to_string(id));
    return {s.getInt(0), s.getText(1), s.getText(2), s.getText(3), s.getDouble(4)};
  }
  std::vector<SkillRecord> listSkills() override {
    SqlStatement& s = stmt("SELECT id, task_name, created_at FROM skills ORDER BY id");
    s.execute();
    std::vector<SkillRecord> out;
    while (s.next()) out.push_back({s.getInt(0), s.getText(1), {}, {}, s.getDouble(2)});
    return out;
  }

  // ---- sessions, samples, events ----
  Id startSession(const SessionInfo& info) override {
    requireName(info.name, "session");
    requireTags(info.tags_json);
    return inTransaction(*c_, [&] {
      SqlStatement& s = stmt(
          "INSERT INTO sessions (name, setup, program, operator_name, started_at, ended_at, tags_json) VALUES (?, ?, "
          "?, ?, ?, NULL, ?)");
      s.bindText(0, info.name);
      s.bindText(1, info.setup);
      s.bindText(2, info.program);
      s.bindText(3, info.operator_name);
      s.bindDouble(4, info.started > 0 ? info.started : unixNow());
      s.bindText(5, info.tags_json);
      s.execute();
      return s.lastInsertId();
    });
  }
  void setSessionTags(Id session, const std::string& tags_json) override {
    requireTags(tags_json);
    inTransaction(*c_, [&] {
      SqlStatement& q = stmt("SELECT COUNT(*) FROM sessions WHERE id = ?");
      q.bindInt(0, session);
      q.execute();
      // (MariaDB counts an UPDATE that changes nothing as 0 rows: the session's existence is asked first.)
      if (!q.next() || q.getInt(0) == 0) notFound("session " + std::to_string(session));
      SqlStatement& s = stmt("UPDATE sessions SET tags_json = ? WHERE id = ?");
      s.bindText(0, tags_json);
      s.bindInt(1, session);
      s.execute();
    });
  }
  void endSession(Id session, double ended) override {
    inTransaction(*c_, [&] {
      SqlStatement& s = stmt("UPDATE sessions SET ended_at = ? WHERE id = ?");
      s.bindDouble(0, ended);
      s.bindInt(1, session);
      s.execute();
    });
  }
  std::vector<SessionInfo> listSessions() override {
    SqlStatement& s = stmt(
        "SELECT s.id, s.name, s.setup, s.program, s.operator_name, s.started_at, s.ended_at, (SELECT COUNT(*) FROM "
        "samples m WHERE m.session_id = s.id), s.tags_json FROM sessions s ORDER BY s.id");
    s.execute();
    std::vector<SessionInfo> out;
    while (s.next()) {
      SessionInfo i;
      i.id = s.getInt(0);
      i.name = s.getText(1);
      i.setup = s.getText(2);
      i.program = s.getText(3);
      i.operator_name = s.getText(4);
      i.started = s.getDouble(5);
      if (!s.isNull(6)) i.ended = s.getDouble(6);
      i.samples = s.getInt(7);
      if (!s.isNull(8)) i.tags_json = s.getText(8);
      out.push_back(std::move(i));
    }
    return out;
  }

  // Idempotent: rows already stored are skipped. On MySQL the duplicate-skipping clause costs
  // about a third of the server's time per row, so the plain INSERT goes first and only a batch
  // that hits a duplicate key (a retry whose first commit did land) is written again with it.
  void insertSamples(Id session, const SampleRow* rows, std::size_t count) override {
    if (count == 0) return;
    if (c_->dialect() == Dialect::kSqlite) {
      insertSampleRows(session, rows, count, " ON CONFLICT DO NOTHING");
      return;
    }
    try {
      insertSampleRows(session, rows, count, "");
    } catch (const StoreError& e) {
      if (e.kind() != Kind::kBadInput) throw;
      insertSampleRows(session, rows, count, " ON DUPLICATE KEY UPDATE seq = seq");
    }
  }

  std::vector<SampleRow> loadSamples(Id session, int track) override {
    SqlStatement& s =
        stmt(std::string("SELECT ") + kSampleColumns + " FROM samples WHERE session_id = ? AND track = ? ORDER BY seq");
    s.bindInt(0, session);
    s.bindInt(1, track);
    s.execute();
    std::vector<SampleRow> out;
    while (s.next()) {
      SampleRow r;
      int c = 1;
      r.track = static_cast<int>(s.getInt(c++));
      r.seq = s.getInt(c++);
      r.t = s.getDouble(c++);
      for (double& v : r.pose) v = s.getDouble(c++);
      r.has_joints = !s.isNull(c);
      for (double& v : r.joints) {
        v = r.has_joints ? s.getDouble(c) : 0.0;
        ++c;
      }
      r.grip = s.getDouble(c++);
      for (double& v : r.force) v = s.getDouble(c++);
      r.pedals = static_cast<std::uint32_t>(s.getInt(c++));
      r.switches = static_cast<std::uint32_t>(s.getInt(c++));
      r.activity = static_cast<std::int32_t>(s.getInt(c++));
      r.has_instrument = !s.isNull(c);
      for (double& v : r.instrument) {
        v = r.has_instrument ? s.getDouble(c) : 0.0;
        ++c;
      }
      out.push_back(r);
    }
    return out;
  }

  std::int64_t countSamples(Id session) override {
    SqlStatement& s = stmt("SELECT COUNT(*) FROM samples WHERE session_id = ?");
    s.bindInt(0, session);
    s.execute();
    return s.next() ? s.getInt(0) : 0;
  }

  Id saveEvent(Id session, const EventRecord& event) override {
    return inTransaction(*c_, [&] {
      SqlStatement& s = stmt("INSERT INTO events (session_id, track, t, kind, data_json) VALUES (?, ?, ?, ?, ?)");
      s.bindInt(0, session);
      s.bindInt(1, event.track);
      s.bindDouble(2, event.t);
      s.bindText(3, event.kind);
      s.bindText(4, event.data_json.empty() ? "{}" : event.data_json);
      s.execute();
      return s.lastInsertId();
    });
  }
  std::vector<EventRecord> loadEvents(Id session) override {
    SqlStatement& s = stmt("SELECT id, track, t, kind, data_json FROM events WHERE session_id = ? ORDER BY t, id");
    s.bindInt(0, session);
    s.execute();
    std::vector<EventRecord> out;
    while (s.next())
      out.push_back({s.getInt(0), static_cast<int>(s.getInt(1)), s.getDouble(2), s.getText(3), s.getText(4)});
    return out;
  }

 private:
  // MariaDB: one bulk execution of the one-row INSERT over columnar arrays (array binding).
  bool bulkInsertSamples(Id session, const SampleRow* rows, std::size_t count, const char* suffix) {
    std::vector<std::vector<std::int64_t>> ints(6, std::vector<std::int64_t>(count));
    std::vector<std::vector<double>> doubles(22, std::vector<double>(count));
    std::vector<char> joint_null(count);
    std::vector<char> instrument_null(count);
    for (std::size_t i = 0; i < count; ++i) {
      const SampleRow& r = rows[i];
      ints[0][i] = session;
      ints[1][i] = r.track;
      ints[2][i] = r.seq;
      ints[3][i] = r.pedals;
      ints[4][i] = r.switches;
      ints[5][i] = r.activity;
      doubles[0][i] = r.t;
      for (std::size_t k = 0; k < 7; ++k) doubles[1 + k][i] = r.pose[k];
      for (std::size_t k = 0; k < 6; ++k) doubles[8 + k][i] = r.has_joints ? r.joints[k] : 0.0;
      doubles[14][i] = r.grip;
      for (std::size_t k = 0; k < 3; ++k) doubles[15 + k][i] = r.force[k];
      joint_null[i] = r.has_joints ? 0 : 1;
      for (std::size_t k = 0; k < 4; ++k) doubles[18 + k][i] = r.has_instrument ? r.instrument[k] : 0.0;
      instrument_null[i] = r.has_instrument ? 0 : 1;
    }
    // Column order of kSampleColumns: 3 ints, t and the pose, 6 nullable joints, grip and force, 3 ints, 4 nullable
    // instrument joints.
    std::vector<BulkColumn> cols;
    cols.reserve(kSampleColumnCount);
    for (std::size_t k = 0; k < 3; ++k) cols.push_back({ints[k].data(), nullptr, nullptr});
    for (std::size_t k = 0; k < 8; ++k) cols.push_back({nullptr, doubles[k].data(), nullptr});
    for (std::size_t k = 8; k < 14; ++k) cols.push_back({nullptr, doubles[k].data(), joint_null.data()});
    for (std::size_t k = 14; k < 18; ++k) cols.push_back({nullptr, doubles[k].data(), nullptr});
    for (std::size_t k = 3; k < 6; ++k) cols.push_back({ints[k].data(), nullptr, nullptr});
    for (std::size_t k = 18; k < 22; ++k) cols.push_back({nullptr, doubles[k].data(), instrument_null.data()});
    return c_->bulkExecute(insertSql("samples", kSampleColumns, kSampleColumnCount, 1, suffix), cols, count);
  }

  void insertSampleRows(Id session, const SampleRow* rows, std::size_t count, const char* suffix) {
    inTransaction(*c_, [&] {
      if (c_->dialect() == Dialect::kMysql && bulkInsertSamples(session, rows, count, suffix)) return;
      insertRows("samples", kSampleColumns, kSampleColumnCount, suffix, count,
                 [&](SqlStatement& st, std::size_t i, int p) {
                   const SampleRow& r = rows[i];
                   st.bindInt(p++, session);
                   st.bindInt(p++, r.track);
                   st.bindInt(p++, r.seq);
                   st.bindDouble(p++, r.t);
                   for (double v : r.pose) st.bindDouble(p++, v);
                   for (double v : r.joints) {
                     if (r.has_joints)
                       st.bindDouble(p++, v);
                     else
                       st.bindNull(p++);
                   }
                   st.bindDouble(p++, r.grip);
                   for (double v : r.force) st.bindDouble(p++, v);
                   st.bindInt(p++, r.pedals);
                   st.bindInt(p++, r.switches);
                   st.bindInt(p++, r.activity);
                   for (double v : r.instrument) {
                     if (r.has_instrument)
                       st.bindDouble(p++, v);
                     else
                       st.bindNull(p++);
                   }
                 });
    });
  }

  SqlStatement& stmt(const std::string& sql) {
    auto it = cache_.find(sql);
    if (it == cache_.end()) it = cache_.emplace(sql, c_->prepare(sql)).first;
    return *it->second;
  }

  // Multi-row INSERTs of up to the connection's row limit, each statement prepared once.
  template <class Bind>
  void insertRows(const char* table, const char* columns, std::size_t column_count, const char* suffix,
                  std::size_t count, Bind&& bind) {
    const std::size_t per = c_->maxRowsPerInsert(column_count);
    for (std::size_t first = 0; first < count; first += per) {
      const std::size_t n = std::min(per, count - first);
      SqlStatement& s = stmt(insertSql(table, columns, column_count, n, suffix));
      for (std::size_t i = 0; i < n; ++i) bind(s, first + i, static_cast<int>(i * column_count));
      s.execute();
    }
  }

  static std::string insertSql(const char* table, const char* columns, std::size_t column_count, std::size_t rows,
                               const char* suffix) {
    std::string one = "(";
    for (std::size_t i = 0; i < column_count; ++i) one += i ? ", ?" : "?";
    one += ")";
    std::string sql = std::string("INSERT INTO ") + table + " (" + columns + ") VALUES ";
    sql.reserve(sql.size() + rows * (one.size() + 2) + 64);
    for (std::size_t r = 0; r < rows; ++r) {
      if (r) sql += ", ";
      sql += one;
    }
    return sql + suffix;
  }

  Id resolveTrajectory(const DemonstrationRecord& record) {
    if (record.trajectory_id != 0) {
      SqlStatement& s = stmt("SELECT id FROM trajectories WHERE id = ?");
      s.bindInt(0, record.trajectory_id);
      s.execute();
      if (!s.next()) notFound("trajectory " + std::to_string(record.trajectory_id));
      return record.trajectory_id;
    }
    if (record.trajectory_name.empty())
      throw StoreError(Kind::kBadInput, url() + ": a demonstration needs a trajectory id or name");
    const std::optional<Id> id = findTrajectory(record.trajectory_name);
    if (!id) notFound("trajectory '" + record.trajectory_name + "'");
    return *id;
  }

  void requireName(const std::string& name, const char* what) const {
    if (name.empty()) throw StoreError(Kind::kBadInput, url() + ": a " + what + " needs a non-empty name");
    if (name.size() > 255)
      throw StoreError(Kind::kBadInput,
                       url() + ": a " + what + " name is at most 255 bytes, found " + std::to_string(name.size()));
    if (!validUtf8(name))
      throw StoreError(Kind::kBadInput, url() + ": the " + what + " name is not valid UTF-8 (byte " +
                                            std::to_string(firstInvalidUtf8(name)) + "); rename it, e.g. --name");
  }
  void requireTags(const std::string& tags_json) const {
    if (!validUtf8(tags_json) || !nlohmann::json::accept(tags_json) || !nlohmann::json::parse(tags_json).is_object())
      throw StoreError(Kind::kBadInput, url() + ": session tags must be a JSON object of UTF-8 text");
  }

  [[noreturn]] void notFound(const std::string& what) const {
    throw StoreError(Kind::kNotFound, url() + ": no " + what);
  }

  std::unique_ptr<SqlConnection> c_;
  std::unordered_map<std::string, std::unique_ptr<SqlStatement>> cache_;
  int version_ = 0;
};

}  // namespace

bool storablePrimitiveType(const std::string& name) {
  return name == "linear" || name == "2d" || name == "force" || name == "sync";
}

std::unique_ptr<Store> openStore(const StoreUrl& url) {
  std::unique_ptr<SqlConnection> c =
      url.backend == StoreUrl::Backend::kSqlite ? openSqliteConnection(url) : openMysqlConnection(url);
  return std::make_unique<SqlStore>(std::move(c));
}

std::unique_ptr<Store> openStore(const std::string& url) { return openStore(StoreUrl::parse(url)); }

void SqlConnection::rollbackQuietly() noexcept {
  try {
    exec("ROLLBACK");
  } catch (...) {  // NOLINT(bugprone-empty-catch): the original error is what the caller reports
  }
}

}  // namespace aramis::storage
