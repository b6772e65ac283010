// The one storage suite, run against SQLite and against the live MariaDB
// fixture (typed tests): round trips of random records compared with the
// originals bit for bit, all-or-nothing writes, idempotent sample inserts, and
// refusal of newer and foreign schemas. Row counts are checked with raw SQL
// beside the Store API.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <functional>
#include <mutex>
#include <thread>
#include <type_traits>

#include "aramis/storage/store.hpp"
#include "recording_support.hpp"
#include "store_backends.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::storage;

namespace {

// Bit-for-bit equality of two recordings (doubles compared with ==).
void expectSameRecording(const io::Recording& a, const io::Recording& b) {
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (const auto& [track, rows] : a.tracks) {
    ASSERT_TRUE(b.tracks.count(track)) << "track " << track;
    const auto& other = b.tracks.at(track);
    ASSERT_EQ(rows.size(), other.size()) << "track " << track;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const io::TrajectorySample &x = rows[i], &y = other[i];
      const bool same = x.t == y.t && x.position == y.position && x.orientation.coeffs() == y.orientation.coeffs() &&
                        x.grip == y.grip && x.force == y.force;
      ASSERT_TRUE(same) << "track " << track << " row " << i;
    }
  }
}

SampleRow randomSample(test::Random& rnd, int track, std::int64_t seq) {
  SampleRow s;
  s.track = track;
  s.seq = seq;
  s.t = static_cast<double>(seq) * 1e-3 + rnd.uniform(0.0, 1e-4);
  for (double& v : s.pose) v = rnd.uniform(-1000.0, 1000.0);
  s.has_joints = rnd.uniform(0.0, 1.0) < 0.5;
  for (double& v : s.joints) v = s.has_joints ? rnd.uniform(-3.0, 3.0) : 0.0;
  s.grip = rnd.uniform(0.0, 1.0);
  for (double& v : s.force) v = rnd.uniform(-10.0, 10.0);
  s.pedals = static_cast<std::uint32_t>(rnd.uniform(0.0, 16.0));
  s.switches = static_cast<std::uint32_t>(rnd.uniform(0.0, 4e9));
  s.activity = static_cast<std::int32_t>(rnd.uniform(-5.0, 50.0));
  s.has_instrument = rnd.uniform(0.0, 1.0) < 0.5;  // schema 3
  for (double& v : s.instrument) v = s.has_instrument ? rnd.uniform(-3.0, 3.0) : 0.0;
  return s;
}

bool sameSample(const SampleRow& a, const SampleRow& b) {
  bool same = a.track == b.track && a.seq == b.seq && a.t == b.t && a.has_joints == b.has_joints && a.grip == b.grip &&
              a.pedals == b.pedals && a.switches == b.switches && a.activity == b.activity;
  for (int i = 0; i < 7; ++i) same = same && a.pose[i] == b.pose[i];
  for (int i = 0; i < 6 && a.has_joints; ++i) same = same && a.joints[i] == b.joints[i];
  for (int i = 0; i < 3; ++i) same = same && a.force[i] == b.force[i];
  same = same && a.has_instrument == b.has_instrument;
  for (int i = 0; i < 4 && a.has_instrument; ++i) same = same && a.instrument[i] == b.instrument[i];
  return same;
}

StoreError::Kind errorKind(const std::function<void()>& fn, std::string* message = nullptr) {
  try {
    fn();
  } catch (const StoreError& e) {
    if (message) *message = e.what();
    return e.kind();
  }
  ADD_FAILURE() << "no StoreError thrown";
  return StoreError::Kind::kQuery;
}

template <class Backend>
class StoreSuite : public ::testing::Test {
 protected:
  Backend backend;
  std::unique_ptr<Store> open() { return openStore(backend.url()); }
};

using Backends = ::testing::Types<test::SqliteBackend, test::MariadbBackend>;
TYPED_TEST_SUITE(StoreSuite, Backends, test::BackendNames);

}  // namespace

TYPED_TEST(StoreSuite, FreshStoreGetsTheLatestSchemaAndReopens) {
  {
    auto store = this->open();
    EXPECT_EQ(store->schemaVersion(), latestSchemaVersion());
    if constexpr (std::is_same_v<TypeParam, test::MariadbBackend>) {
      EXPECT_NE(store->url().find(":***@"), std::string::npos) << store->url();
      EXPECT_EQ(store->url().find(test::mariadbValue("ARAMIS_TEST_MARIADB_PASSWORD")), std::string::npos);
    } else {
      EXPECT_EQ(store->url(), this->backend.url());
    }
  }
  auto again = this->open();  // migrations are not applied twice
  EXPECT_EQ(again->schemaVersion(), latestSchemaVersion());
  EXPECT_EQ(this->backend.scalar("SELECT COUNT(*) FROM schema_version"), latestSchemaVersion());
}

// Processes that open a new store at the same moment (two imports, a recorder and the GUI): the schema is
// created once under the dialect's lock (SQLite: BEGIN IMMEDIATE; MariaDB: GET_LOCK), and every opener's
// write lands. It used to fail with "table schema_version already exists" and lose that import.
TYPED_TEST(StoreSuite, ConcurrentOpensOfANewStoreMigrateOnceAndLoseNothing) {
  for (int trial = 0; trial < 4; ++trial) {
    TypeParam fresh;
    constexpr int kOpeners = 4;
    std::vector<std::thread> openers;
    std::atomic<int> failures{0};
    std::mutex what_mutex;
    std::string what;
    for (int k = 0; k < kOpeners; ++k)
      openers.emplace_back([&, k] {
        try {
          auto store = openStore(fresh.url());
          io::Recording r;
          r.tracks[1].push_back({});
          store->importTrajectory("opener-" + std::to_string(k), r);
        } catch (const StoreError& e) {
          ++failures;
          const std::lock_guard<std::mutex> lock(what_mutex);
          what = e.what();
        }
      });
    for (auto& t : openers) t.join();
    EXPECT_EQ(failures.load(), 0) << what;
    EXPECT_EQ(fresh.scalar("SELECT COUNT(*) FROM schema_version"), latestSchemaVersion());
    EXPECT_EQ(fresh.scalar("SELECT COUNT(*) FROM trajectories"), kOpeners);
  }
}

TYPED_TEST(StoreSuite, RandomTrajectoriesRoundTripBitForBit) {
  test::Random rnd(401);
  auto store = this->open();
  std::vector<std::pair<Id, io::Recording>> saved;
  for (int round = 0; round < 12; ++round) {
    const int tracks = 1 + round % 4;
    const io::Recording r = test::randomRecording(rnd, 1 + round * 37, tracks);
    saved.emplace_back(store->importTrajectory("demo-" + std::to_string(round), r), r);
  }
  for (const auto& [id, r] : saved) expectSameRecording(store->loadTrajectory(id), r);
  const auto list = store->listTrajectories();
  ASSERT_EQ(list.size(), saved.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    EXPECT_EQ(list[i].id, saved[i].first);
    EXPECT_EQ(list[i].rows, static_cast<std::int64_t>(saved[i].second.rowCount()));
  }
  EXPECT_EQ(store->findTrajectory("demo-3"), saved[3].first);
  EXPECT_FALSE(store->findTrajectory("nothing"));
  EXPECT_EQ(errorKind([&] { store->loadTrajectory(saved.back().first + 1000); }), StoreError::Kind::kNotFound);
}

TYPED_TEST(StoreSuite, HundredThousandRowDemonstrationRoundTripsUnchanged) {
  test::Random rnd(402);
  const io::Recording big = test::randomRecording(rnd, 25000);
  ASSERT_EQ(big.rowCount(), 100000U);
  Id id = 0;
  {
    auto store = this->open();
    id = store->importTrajectory("knot-100k", big);
  }
  EXPECT_EQ(this->backend.scalar("SELECT COUNT(*) FROM trajectory_rows WHERE trajectory_id = " + std::to_string(id)),
            100000);
  auto store = this->open();
  expectSameRecording(store->loadTrajectory(id), big);
  DemonstrationRecord d;
  d.trajectory_name = "knot-100k";
  d.task_name = "knot-tying";
  d.primitives = {{1, 1, "linear", 0.5, 1.5, R"({"p0":[1,2,3]})"}, {2, 1, "force", 1.0, 2.0, R"({"fmax":3.5})"}};
  const Id demo = store->saveDemonstration(d);
  const auto knowledge = store->loadKnowledge("knot-tying");
  ASSERT_EQ(knowledge.size(), 1U);
  EXPECT_EQ(knowledge[0].id, demo);
  EXPECT_EQ(knowledge[0].trajectory_id, id);
}

TYPED_TEST(StoreSuite, KnowledgeBaseKeepsDemonstrationsWithTheirPrimitives) {
  test::Random rnd(403);
  auto store = this->open();
  const Id traj = store->importTrajectory("demo", test::randomRecording(rnd, 20));
  std::vector<DemonstrationRecord> saved;
  for (int k = 0; k < 8; ++k) {
    DemonstrationRecord d;
    d.trajectory_id = traj;
    d.task_name = k % 3 == 0 ? "winding" : "knot-tying";
    d.accepted = k % 4 != 1;
    const int n = 1 + k % 5;
    for (int i = 0; i < n; ++i) {
      PrimitiveRecord p;
      p.track = 1 + i % 3;
      p.index = 1 + i / 3;
      p.type = std::array<const char*, 4>{"linear", "2d", "force", "sync"}[i % 4];
      p.t0 = rnd.uniform(0.0, 10.0);
      p.t1 = p.t0 + rnd.uniform(0.0, 5.0);
      p.features_json = "{\"k\":" + std::to_string(k) + ",\"i\":" + std::to_string(i) + "}";
      d.primitives.push_back(p);
    }
    d.id = store->saveDemonstration(d);
    saved.push_back(d);
  }
  for (const std::string task : {"winding", "knot-tying"}) {
    const auto loaded = store->loadKnowledge(task);
    std::vector<const DemonstrationRecord*> expected;
    for (const auto& d : saved)
      if (d.task_name == task) expected.push_back(&d);
    ASSERT_EQ(loaded.size(), expected.size());
    for (std::size_t i = 0; i < loaded.size(); ++i) {
      const DemonstrationRecord& e = *expected[i];
      EXPECT_EQ(loaded[i].id, e.id);
      EXPECT_EQ(loaded[i].trajectory_name, "demo");
      EXPECT_EQ(loaded[i].accepted, e.accepted);
      auto sorted = e.primitives;
      std::sort(sorted.begin(), sorted.end(),
                [](const auto& a, const auto& b) { return std::pair(a.track, a.index) < std::pair(b.track, b.index); });
      ASSERT_EQ(loaded[i].primitives.size(), sorted.size());
      for (std::size_t j = 0; j < sorted.size(); ++j) {
        const auto &a = loaded[i].primitives[j], &b = sorted[j];
        EXPECT_TRUE(a.track == b.track && a.index == b.index && a.type == b.type && a.t0 == b.t0 && a.t1 == b.t1 &&
                    a.features_json == b.features_json);
      }
    }
  }
  std::int64_t primitives = 0;
  for (const auto& e : store->listKnowledge()) primitives += e.primitives;
  EXPECT_EQ(store->listKnowledge().size(), saved.size());
  EXPECT_EQ(primitives, this->backend.scalar("SELECT COUNT(*) FROM primitives"));
}

TYPED_TEST(StoreSuite, AFailingDemonstrationLeavesNothingBehind) {
  test::Random rnd(404);
  auto store = this->open();
  const Id traj = store->importTrajectory("demo", test::randomRecording(rnd, 5));
  DemonstrationRecord d;
  d.trajectory_id = traj;
  d.task_name = "knot-tying";
  d.primitives = {{1, 1, "linear", 0, 1, "{}"},
                  {1, 2, "2d", 1, 2, "{}"},
                  {1, 1, "sync", 2, 3, "{}"}};  // the same (track, index) twice
  EXPECT_EQ(errorKind([&] { store->saveDemonstration(d); }), StoreError::Kind::kBadInput);
  d.primitives.pop_back();
  // A tasklet type the schema does not store (a release) is refused before the database sees it.
  d.primitives.push_back({1, 3, "release", 2, 3, "{}"});
  EXPECT_EQ(errorKind([&] { store->saveDemonstration(d); }), StoreError::Kind::kBadInput);
  d.primitives.pop_back();
  d.trajectory_id = traj + 99;
  EXPECT_EQ(errorKind([&] { store->saveDemonstration(d); }), StoreError::Kind::kNotFound);
  d.trajectory_id = 0;
  d.trajectory_name = "no-such-trajectory";
  EXPECT_EQ(errorKind([&] { store->saveDemonstration(d); }), StoreError::Kind::kNotFound);
  EXPECT_EQ(this->backend.scalar("SELECT COUNT(*) FROM demonstrations"), 0);
  EXPECT_EQ(this->backend.scalar("SELECT COUNT(*) FROM primitives"), 0);
  // The store is still usable after the rollbacks.
  d.trajectory_name = "demo";
  EXPECT_GT(store->saveDemonstration(d), 0);
  EXPECT_EQ(this->backend.scalar("SELECT COUNT(*) FROM primitives"), 2);
}

TYPED_TEST(StoreSuite, PlansTasksAndSkillsRoundTrip) {
  auto store = this->open();
  // Long texts (beyond any initial fetch buffer) and non-ASCII names.
  std::string big_plan = R"({"track": 2, "interpolation": "spline", "mode": "stop", "keyframes": [)";
  for (int i = 0; i < 4000; ++i) big_plan += std::string(i ? "," : "") + R"({"t": )" + std::to_string(i) + "}";
  big_plan += "]}";
  const Id p1 = store->saveKeyframePlan("Knoten-Übung", 2, big_plan);
  const Id p2 = store->saveKeyframePlan("short", 1, "{}");
  EXPECT_EQ(store->loadKeyframePlan(p1).json, big_plan);
  EXPECT_EQ(store->loadKeyframePlan(p1).name, "Knoten-Übung");
  EXPECT_EQ(store->loadKeyframePlan(p2).track, 1);
  ASSERT_EQ(store->listKeyframePlans().size(), 2U);
  EXPECT_EQ(errorKind([&] { store->loadKeyframePlan(p2 + 10); }), StoreError::Kind::kNotFound);

  store->saveTask("knot-tying", R"({"v":1})");
  store->saveTask("knot-tying", R"({"v":2})");  // replaces
  store->saveTask("winding", big_plan);
  EXPECT_EQ(store->loadTask("knot-tying"), R"({"v":2})");
  EXPECT_EQ(store->loadTask("winding"), big_plan);
  EXPECT_EQ(store->listTasks(), (std::vector<std::string>{"knot-tying", "winding"}));
  EXPECT_EQ(errorKind([&] { store->loadTask("nope"); }), StoreError::Kind::kNotFound);
  EXPECT_EQ(errorKind([&] { store->saveTask("", "{}"); }), StoreError::Kind::kBadInput);

  const Id s = store->saveSkill({0, "knot-tying", big_plan, R"({"ok":true})", 0});
  const SkillRecord loaded = store->loadSkill(s);
  EXPECT_EQ(loaded.scene_json, big_plan);
  EXPECT_EQ(loaded.result_json, R"({"ok":true})");
  EXPECT_GT(loaded.created, 1.6e9);
  ASSERT_EQ(store->listSkills().size(), 1U);
}

TYPED_TEST(StoreSuite, SamplesAreStoredOnceEvenWhenInsertedAgain) {
  test::Random rnd(405);
  auto store = this->open();
  const Id session = store->startSession({0, "bench", "default", "teleop", "dr-who", 0, {}, 0});
  std::vector<SampleRow> rows;
  for (int track = 1; track <= 3; ++track)
    for (int seq = 0; seq < 1500; ++seq) rows.push_back(randomSample(rnd, track, seq));
  store->insertSamples(session, rows.data(), 2000);
  store->insertSamples(session, rows.data() + 1000, rows.size() - 1000);  // overlaps 1000 rows already stored
  store->insertSamples(session, rows.data(), rows.size());                // all again
  EXPECT_EQ(store->countSamples(session), static_cast<std::int64_t>(rows.size()));
  EXPECT_EQ(this->backend.scalar("SELECT COUNT(*) FROM samples"), static_cast<long long>(rows.size()));
  for (int track = 1; track <= 3; ++track) {
    const auto loaded = store->loadSamples(session, track);
    ASSERT_EQ(loaded.size(), 1500U);
    for (std::size_t i = 0; i < loaded.size(); ++i)
      ASSERT_TRUE(sameSample(loaded[i], rows[static_cast<std::size_t>(track - 1) * 1500 + i])) << track << "/" << i;
  }
  store->saveEvent(session, {0, 1, 0.25, "grip-closed", ""});
  store->saveEvent(session, {0, 2, 0.125, "pedal", R"({"pedal":1})"});
  const auto events = store->loadEvents(session);
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].kind, "pedal");
  EXPECT_EQ(events[1].data_json, "{}");
  store->endSession(session, 1.7e9);
  const auto sessions = store->listSessions();
  ASSERT_EQ(sessions.size(), 1U);
  EXPECT_EQ(sessions[0].operator_name, "dr-who");
  EXPECT_EQ(sessions[0].ended, 1.7e9);
  EXPECT_EQ(sessions[0].samples, static_cast<std::int64_t>(rows.size()));
}

TYPED_TEST(StoreSuite, ANewerSchemaIsRefused) {
  { this->open(); }
  this->backend.exec("INSERT INTO schema_version (version, applied_at) VALUES (" +
                     std::to_string(latestSchemaVersion() + 7) + ", 0)");
  std::string message;
  EXPECT_EQ(errorKind([&] { this->open(); }, &message), StoreError::Kind::kSchemaVersion);
  EXPECT_NE(message.find("schema version " + std::to_string(latestSchemaVersion() + 7)), std::string::npos) << message;
  if constexpr (std::is_same_v<TypeParam, test::MariadbBackend>) {
    EXPECT_EQ(message.find(test::mariadbValue("ARAMIS_TEST_MARIADB_PASSWORD")), std::string::npos);
  }
}

TYPED_TEST(StoreSuite, AForeignSchemaIsRefusedAndLeftAlone) {
  this->backend.exec("CREATE TABLE patients (id INTEGER PRIMARY KEY, name VARCHAR(40))");
  std::string message;
  EXPECT_EQ(errorKind([&] { this->open(); }, &message), StoreError::Kind::kForeignSchema);
  EXPECT_NE(message.find("patients"), std::string::npos) << message;
  EXPECT_EQ(this->backend.scalar("SELECT COUNT(*) FROM patients"), 0);
  EXPECT_THROW(this->backend.scalar("SELECT COUNT(*) FROM schema_version"), std::runtime_error);
}
