// The recorder against SQLite through a store wrapper that can be taken down
// (every call then fails as unreachable), lose a commit acknowledgement (the
// insert lands, the caller sees an error) or stall. Invariants: every sample is
// stored exactly once (counted by SQL beside the recorder) and equals what the
// producer pushed; stored + lost == generated always; loss is only ever counted,
// and reported when the spool cannot be written.
#include "aramis/storage/recorder.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "store_backends.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::storage;

namespace {

struct Faults {
  std::atomic<bool> down{false};
  std::atomic<int> lose_acks{0};  // next N sample inserts land but report failure
  std::atomic<int> stall_ms{0};   // each sample insert sleeps this long first
  std::atomic<int> inserts{0};
};

StoreError unreachable() { return StoreError(StoreError::Kind::kUnreachable, "test store: server unreachable"); }

// Delegates to a real store unless the faults say otherwise.
class FlakyStore final : public Store {
 public:
  FlakyStore(std::unique_ptr<Store> inner, Faults& f) : s_(std::move(inner)), f_(f) {}
  std::string url() const override { return s_->url(); }
  int schemaVersion() const override { return s_->schemaVersion(); }
  Id importTrajectory(const std::string& n, const io::Recording& r) override { return up().importTrajectory(n, r); }
  io::Recording loadTrajectory(Id id) override { return up().loadTrajectory(id); }
  std::vector<TrajectoryInfo> listTrajectories() override { return up().listTrajectories(); }
  std::optional<Id> findTrajectory(const std::string& n) override { return up().findTrajectory(n); }
  Id saveKeyframePlan(const std::string& n, int t, const std::string& j) override {
    return up().saveKeyframePlan(n, t, j);
  }
  KeyFramePlanRecord loadKeyframePlan(Id id) override { return up().loadKeyframePlan(id); }
  std::vector<KeyFramePlanRecord> listKeyframePlans() override { return up().listKeyframePlans(); }
  void saveTask(const std::string& n, const std::string& j) override { up().saveTask(n, j); }
  std::string loadTask(const std::string& n) override { return up().loadTask(n); }
  std::vector<std::string> listTasks() override { return up().listTasks(); }
  Id saveDemonstration(const DemonstrationRecord& r) override { return up().saveDemonstration(r); }
  std::vector<DemonstrationRecord> loadKnowledge(const std::string& t) override { return up().loadKnowledge(t); }
  std::vector<KnowledgeEntry> listKnowledge() override { return up().listKnowledge(); }
  Id saveSkill(const SkillRecord& r) override { return up().saveSkill(r); }
  SkillRecord loadSkill(Id id) override { return up().loadSkill(id); }
  std::vector<SkillRecord> listSkills() override { return up().listSkills(); }
  Id startSession(const SessionInfo& i) override { return up().startSession(i); }
  void endSession(Id s, double e) override { up().endSession(s, e); }
  std::vector<SessionInfo> listSessions() override { return up().listSessions(); }
  void setSessionTags(Id s, const std::string& tags) override { up().setSessionTags(s, tags); }
  void insertSamples(Id session, const SampleRow* rows, std::size_t count) override {
    if (const int ms = f_.stall_ms.load()) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    up().insertSamples(session, rows, count);
    f_.inserts.fetch_add(1);
    if (f_.lose_acks.load() > 0) {
      f_.lose_acks.fetch_sub(1);
      dead_ = true;  // the connection is gone after a lost acknowledgement
      throw StoreError(StoreError::Kind::kUnreachable, "test store: lost the commit acknowledgement");
    }
  }
  std::vector<SampleRow> loadSamples(Id s, int t) override { return up().loadSamples(s, t); }
  std::int64_t countSamples(Id s) override { return up().countSamples(s); }
  Id saveEvent(Id s, const EventRecord& e) override { return up().saveEvent(s, e); }
  std::vector<EventRecord> loadEvents(Id s) override { return up().loadEvents(s); }

 private:
  Store& up() {
    if (dead_ || f_.down.load()) {
      dead_ = true;  // like a real connection: once lost, this store object stays dead
      throw unreachable();
    }
    return *s_;
  }
  std::unique_ptr<Store> s_;
  Faults& f_;
  bool dead_ = false;
};

Recorder::Connector flakyConnector(const std::string& url, Faults& f) {
  return [url, &f]() -> std::unique_ptr<Store> {
    if (f.down.load()) throw unreachable();
    return std::make_unique<FlakyStore>(openStore(url), f);
  };
}

SampleRow syntheticSample(int track, std::int64_t i) {
  SampleRow s;
  const double t = static_cast<double>(i) * 1e-3;
  s.t = t;
  s.pose[0] = 100.0 * track + std::sin(t);
  s.pose[1] = std::cos(t);
  s.pose[2] = static_cast<double>(i);
  s.has_joints = i % 3 != 0;
  for (int k = 0; k < 6; ++k) s.joints[k] = 0.1 * k + t;
  s.grip = static_cast<double>(i % 2);
  s.force[2] = -t;
  s.pedals = static_cast<std::uint32_t>(i % 4);
  s.switches = static_cast<std::uint32_t>(track);
  s.activity = static_cast<std::int32_t>(i / 1000);
  return s;
}

// Producers push `per_track` samples each, pausing `pause_every` samples for `pause` (pacing, not timing checks).
void produce(Recorder& r, const std::vector<int>& tracks, std::int64_t per_track, std::int64_t pause_every = 500,
             std::chrono::microseconds pause = std::chrono::microseconds(2000)) {
  std::vector<std::thread> threads;
  for (int track : tracks)
    threads.emplace_back([&r, track, per_track, pause_every, pause] {
      Recorder::Producer& p = r.producer(track);
      for (std::int64_t i = 0; i < per_track; ++i) {
        p.push(syntheticSample(track, i));
        if (i % pause_every == pause_every - 1) std::this_thread::sleep_for(pause);
      }
    });
  for (auto& t : threads) t.join();
}

RecorderConfig configFor(const std::string& url) {
  RecorderConfig c;
  c.url = url;
  c.session.name = "recorder-test";
  c.tracks = {1, 2, 3, 4};
  c.reconnect_interval_s = 0.01;
  c.drain_timeout_s = 30;
  c.spool_path = std::filesystem::temp_directory_path() /
                 ("aramis_spool_test_" + std::to_string(getpid()) + "_" + std::to_string(test::uniqueNumber()));
  return c;
}

void expectAllStoredOnce(test::SqliteBackend& db, Id session, std::int64_t per_track, const std::vector<int>& tracks) {
  auto store = openStore(db.url());
  EXPECT_EQ(db.scalar("SELECT COUNT(*) FROM samples WHERE session_id = " + std::to_string(session)),
            per_track * static_cast<std::int64_t>(tracks.size()));
  for (int track : tracks) {
    const auto rows = store->loadSamples(session, track);
    ASSERT_EQ(static_cast<std::int64_t>(rows.size()), per_track) << "track " << track;
    for (std::int64_t i = 0; i < per_track; ++i) {
      const SampleRow& got = rows[static_cast<std::size_t>(i)];
      const SampleRow want = syntheticSample(track, i);
      ASSERT_TRUE(got.seq == i && got.track == track && got.t == want.t && got.pose[0] == want.pose[0] &&
                  got.pose[2] == want.pose[2] && got.has_joints == want.has_joints && got.pedals == want.pedals &&
                  got.activity == want.activity)
          << "track " << track << " seq " << i;
    }
  }
}

}  // namespace

TEST(Recorder, StoresEverySampleOfFourProducersOnce) {
  test::SqliteBackend db;
  Recorder r(configFor(db.url()));
  produce(r, {1, 2, 3, 4}, 6000);
  r.stop();
  const RecorderCounters c = r.counters();
  EXPECT_EQ(c.generated, 24000);
  EXPECT_EQ(c.lost, 0);
  EXPECT_EQ(c.stored, c.generated);
  EXPECT_EQ(c.reconnects, 0);
  EXPECT_GE(c.max_queue, 1);
  expectAllStoredOnce(db, r.session(), 6000, {1, 2, 3, 4});
  EXPECT_FALSE(std::filesystem::exists(r.spoolPath()));
  EXPECT_TRUE(openStore(db.url())->listSessions().at(0).ended.has_value());
}

TEST(Recorder, OutagesAndLostAcknowledgementsLoseNothingAndDuplicateNothing) {
  test::SqliteBackend db;
  Faults f;
  std::vector<std::string> log;
  std::mutex log_mutex;
  Recorder r(configFor(db.url()), flakyConnector(db.url(), f), [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(log_mutex);
    log.push_back(line);
  });
  std::thread chaos([&] {
    for (int outage = 0; outage < 4; ++outage) {
      std::this_thread::sleep_for(std::chrono::milliseconds(150));
      if (outage % 2 == 1) f.lose_acks = 2;  // commits that land but whose acknowledgement is lost
      f.down = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      f.down = false;
    }
  });
  produce(r, {1, 2, 3, 4}, 8000, 100, std::chrono::microseconds(10000));
  chaos.join();
  r.stop();
  const RecorderCounters c = r.counters();
  EXPECT_EQ(c.generated, 32000);
  EXPECT_EQ(c.lost, 0);
  EXPECT_EQ(c.stored, c.generated);
  EXPECT_EQ(c.spooled, 0);
  EXPECT_GE(c.reconnects, 2);
  EXPECT_FALSE(c.spool_failed);
  expectAllStoredOnce(db, r.session(), 8000, {1, 2, 3, 4});
  bool spooled = false;
  for (const auto& line : log) spooled = spooled || line.find("spooling to") != std::string::npos;
  EXPECT_TRUE(spooled);
}

TEST(Recorder, AFullSpoolDiskIsReportedAndCountedAsLost) {
  test::SqliteBackend db;
  Faults f;
  RecorderConfig config = configFor(db.url());
  config.spool_path = "/dev/full";  // every write fails with ENOSPC
  config.drain_timeout_s = 1;
  std::vector<std::string> log;
  std::mutex log_mutex;
  Recorder r(config, flakyConnector(db.url(), f), [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(log_mutex);
    log.push_back(line);
  });
  produce(r, {1, 2}, 1000);
  f.down = true;
  produce(r, {3, 4}, 1000);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  f.down = false;
  r.stop();
  const RecorderCounters c = r.counters();
  EXPECT_EQ(c.generated, 4000);
  EXPECT_TRUE(c.spool_failed);
  EXPECT_GT(c.lost, 0);
  EXPECT_EQ(c.stored + c.lost, c.generated);
  EXPECT_EQ(db.scalar("SELECT COUNT(*) FROM samples"), c.stored);
  EXPECT_NE(c.last_error.find("full"), std::string::npos) << c.last_error;
  bool reported = false;
  for (const auto& line : log) reported = reported || line.find("samples are being lost") != std::string::npos;
  EXPECT_TRUE(reported);
}

TEST(Recorder, AFullRingLosesSamplesCountedNeverBlocking) {
  test::SqliteBackend db;
  Faults f;
  f.stall_ms = 50;  // a slow store: the writer falls behind a tiny ring
  RecorderConfig config = configFor(db.url());
  config.ring_capacity = 8;
  config.tracks = {1};
  Recorder r(config, flakyConnector(db.url(), f));
  produce(r, {1}, 5000, 1000000);  // no pacing at all
  f.stall_ms = 0;
  r.stop();
  const RecorderCounters c = r.counters();
  EXPECT_EQ(c.generated, 5000);
  EXPECT_GT(c.lost, 0);
  EXPECT_EQ(c.stored + c.lost, c.generated);
  EXPECT_EQ(db.scalar("SELECT COUNT(*) FROM samples"), c.stored);
  EXPECT_LE(c.max_queue, 8);
}

TEST(Recorder, AnUnreachableStoreAtStartIsAnError) {
  test::SqliteBackend db;
  Faults f;
  f.down = true;
  EXPECT_THROW(Recorder(configFor(db.url()), flakyConnector(db.url(), f)), StoreError);
}
