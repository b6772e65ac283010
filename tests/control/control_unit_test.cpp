// ControlUnit: the central stop halts every robot thread within one cycle and brings every link to its safe state;
// the collision gate stops the threads before a commanded collision is sent; the seqlock exchange under load
// (the suite also runs under ThreadSanitizer).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "aramis/control/control_unit.hpp"
#include "aramis/hal/melfa/mitsubishi_6sl.hpp"
#include "aramis/hal/simulated_instrument.hpp"
#include "aramis/storage/store.hpp"
#include "hal_test_support.hpp"

namespace aramis::test {
namespace {

// A robot that records what the robot thread asks of it (all fields touched by that thread only, but the counters
// the test reads while it runs are atomics).
class RecordingRobot final : public hal::Robot {
 public:
  explicit RecordingRobot(const model::Track& t) : desc_(t.robot), q_(t.home) {}
  const model::RobotDescription& description() const override { return desc_; }
  hal::LinkState state() const override { return state_.load(); }
  std::string lastFault() const override { return {}; }
  void connect() override { state_ = hal::LinkState::Connected; }
  void disconnect() noexcept override { state_ = hal::LinkState::Disconnected; }
  void servosOn() override {}
  void servosOff() override {}
  bool servosAreOn() override { return true; }
  kinematics::Joints readJoints() override { return q_; }
  void startRealTime() override { state_ = hal::LinkState::RealTime; }
  hal::CycleResult tick(const kinematics::Joints& command) override {
    ticks.fetch_add(1);
    hal::CycleResult r;
    r.sent = true;
    r.reply = true;
    r.measured = q_;
    r.controller_cycle = ++cycle_;
    q_ = command;
    return r;
  }
  void stopRealTime() noexcept override { state_ = hal::LinkState::Connected; }
  std::uint64_t commandCycle() override { return cycle_ + 1; }  // one command per tick, each its own cycle
  void safeStop() noexcept override {
    end_sent.store(true);
    state_ = hal::LinkState::Connected;
  }
  std::chrono::nanoseconds controllerCycle() const override { return std::chrono::microseconds(7110); }

  std::atomic<std::uint64_t> ticks{0};

  std::atomic<bool> end_sent{false};

 private:
  model::RobotDescription desc_;
  kinematics::Joints q_;
  std::uint64_t cycle_ = 0;
  std::atomic<hal::LinkState> state_{hal::LinkState::Connected};
};

// One RecordingRobot per track of the set-up, attached to the unit; the unit owns them.
std::vector<RecordingRobot*> attachRecordingRobots(control::ControlUnit& unit, const model::SetUp& setup) {
  std::vector<RecordingRobot*> robots;
  for (const model::Track& t : setup.tracks) {
    auto r = std::make_unique<RecordingRobot>(t);
    robots.push_back(r.get());
    unit.attachRobot(t.id, std::move(r));
  }
  return robots;
}

// A simulated PHANToM whose every pose entry equals the frame number: a torn read would show mixed entries.
class CountingPhantom final : public hal::PhantomDevice {
 public:
  std::string name() const override { return "phantom-test"; }
  void open() override {}
  void close() noexcept override {}
  hal::StylusState servoFrame(const kinematics::Vector3& /*force*/) override {
    hal::StylusState s;
    ++frame_;
    s.frame = frame_;
    s.pose.matrix().setConstant(static_cast<double>(frame_));
    s.joints_rad.setConstant(static_cast<double>(frame_));
    return s;
  }
  double peakForceN() const override { return 8.5; }

 private:
  std::uint64_t frame_ = 0;
};

// SCHED_OTHER in the tests: they check the exchange and the stop, not scheduling (rt-bench covers SCHED_FIFO), and
// FIFO threads would starve the test's own threads on a shared 2-CPU machine.
control::ControlUnitOptions quietOptions(LogSink& sink) {
  control::ControlUnitOptions o;
  o.realtime = false;
  o.lock_memory = false;
  o.log = sink.fn();
  return o;
}

TEST(ControlUnit, EmergencyStopHaltsEveryRobotThreadWithinOneCycle) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  LogSink sink;
  control::ControlUnit unit(setup, quietOptions(sink));
  const std::vector<RecordingRobot*> robots = attachRecordingRobots(unit, setup);
  unit.start();
  const std::int64_t t0 = control::monotonicNs();
  auto ran = [&] {
    for (auto* r : robots)
      if (r->ticks.load() <= 20) return false;
    return true;
  };
  while ((control::monotonicNs() - t0 < 200000000LL || !ran()) && control::monotonicNs() - t0 < 10000000000LL) {
    const double t = static_cast<double>(control::monotonicNs() - t0) * 1e-9;
    for (const model::Track& tr : setup.tracks) {
      kinematics::Joints q = tr.home;
      q[5] += 0.05 * std::sin(2 * kinematics::kPi * t);
      unit.command(tr.id, q);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  unit.emergencyStop("test: pedal");
  std::vector<std::uint64_t> at_stop;
  for (auto* r : robots) at_stop.push_back(r->ticks.load());
  std::vector<control::RobotSample> samples_at_stop;
  for (const model::Track& tr : setup.tracks) samples_at_stop.push_back(unit.robot(tr.id));
  // Commands keep coming after the stop: they must not move anything.
  for (int i = 0; i < 20; ++i) {
    for (const model::Track& tr : setup.tracks) unit.command(tr.id, tr.home);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  unit.waitRobotsHalted();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    EXPECT_GT(at_stop[i], 20U) << "track " << setup.tracks[i].id << " ran";
    EXPECT_LE(robots[i]->ticks.load(), at_stop[i] + 1) << "at most the tick in progress when the stop came";
    EXPECT_TRUE(robots[i]->end_sent.load()) << "safe stop on track " << setup.tracks[i].id;
    const control::RobotSample after = unit.robot(setup.tracks[i].id);
    EXPECT_FALSE(after.running);
    EXPECT_LE(after.ticks, samples_at_stop[i].ticks + 1);
    if (after.ticks == samples_at_stop[i].ticks) {
      EXPECT_EQ(after.commanded, samples_at_stop[i].commanded);
    }
  }
  EXPECT_EQ(unit.stopReason(), "test: pedal");
  EXPECT_NE(sink.all().find("central stop: test: pedal"), std::string::npos) << sink.all();
  unit.stop();
}

TEST(ControlUnit, EmergencyStopBringsRealLinksToTheSafeState) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  LogSink sink;
  control::ControlUnit unit(setup, quietOptions(sink));
  std::vector<std::unique_ptr<Sim>> sims;
  std::vector<hal::Mitsubishi6SL*> links;
  for (int id : {1, 2}) {
    const model::Track& t = setup.track(id);
    sims.push_back(std::make_unique<Sim>(homeArgs(t)));
    auto link = connectedLink(t, *sims.back(), sink);
    links.push_back(link.get());
    unit.attachRobot(id, std::move(link));
  }
  unit.useCollisionGate();
  unit.start();
  for (int i = 0; i < 500; ++i) {
    if (unit.robot(1).controller_cycle >= 25 && unit.robot(2).controller_cycle >= 25) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  unit.emergencyStop("test: estop");
  unit.waitRobotsHalted();
  for (std::size_t i = 0; i < links.size(); ++i) {
    EXPECT_EQ(links[i]->stats().end_sent, 1U);
    EXPECT_GT(links[i]->stats().sent, 20U);
    EXPECT_EQ(links[i]->state(), hal::LinkState::Connected);
    EXPECT_FALSE(links[i]->servosAreOn());
    const std::string log = sims[i]->stopAndLog();
    EXPECT_NE(log.find("END packet received"), std::string::npos) << log;
    EXPECT_NE(log.find("servos off (SRVOFF)"), std::string::npos) << log;
  }
  EXPECT_NE(sink.all().find("safe stop"), std::string::npos);
  unit.stop();
}

TEST(ControlUnit, CollisionGateStopsBeforeACommandedCollisionIsSent) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  collision::SetUpCollisionModel model(setup);
  // Independently of the ControlUnit: find a J1 offset of track 1 that collides with the others at home.
  collision::TrackJoints joints = model.homeJoints();
  ASSERT_FALSE(model.collides(joints));
  double hit = 0;
  for (double d = 0.01; d < 1.5 && hit == 0; d += 0.01) {
    for (const double sign : {1.0, -1.0}) {
      joints = model.homeJoints();
      joints[0].robot[0] += sign * d;
      if (setup.track(1).robot.chain.withinLimits(joints[0].robot) && model.collides(joints)) {
        hit = sign * d;
        break;
      }
    }
  }
  ASSERT_NE(hit, 0.0) << "no colliding J1 offset found for track 1";
  LogSink sink;
  control::ControlUnit unit(setup, quietOptions(sink));
  const std::vector<RecordingRobot*> robots = attachRecordingRobots(unit, setup);
  unit.useCollisionGate();
  unit.start();
  kinematics::Joints target = setup.track(1).home;
  target[0] += hit * 1.5;
  unit.command(1, target);
  for (int i = 0; i < 5000 && !unit.emergencyStopped(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(unit.emergencyStopped()) << "no stop on a commanded collision";
  unit.waitRobotsHalted();
  EXPECT_NE(unit.stopReason().find("predicted collision right."), std::string::npos) << unit.stopReason();
  for (auto* r : robots) EXPECT_TRUE(r->end_sent.load());
  // What was sent last is collision free: the gate stopped before the colliding command.
  collision::TrackJoints sent = model.homeJoints();
  const control::RobotSample s = unit.robot(1);
  for (int j = 0; j < 6; ++j) sent[0].robot[j] = s.commanded[static_cast<std::size_t>(j)];
  EXPECT_FALSE(model.collides(sent));
  EXPECT_GT(std::abs(s.commanded[0] - setup.track(1).home[0]), 0.5 * std::abs(hit)) << "it did move towards it";
  unit.stop();
}

TEST(ControlUnit, CommandsAreLimitedToJointAndSpeedLimits) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  LogSink sink;
  control::ControlUnit unit(setup, quietOptions(sink));
  const model::Track& t = setup.track(1);
  unit.attachRobot(1, std::make_unique<RecordingRobot>(t));
  unit.start();
  kinematics::Joints far = t.home;
  far[0] = 10.0;  // beyond +170 deg
  unit.command(1, far);
  const double step = t.robot.chain.limits(0).max_speed_rad_s * 0.00711;
  control::RobotSample prev = unit.robot(1);
  for (int i = 0; i < 300; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const control::RobotSample s = unit.robot(1);
    EXPECT_LE(s.commanded[0], t.robot.chain.limits(0).max_rad + 1e-12);
    if (s.ticks == prev.ticks + 1) {
      EXPECT_LE(std::abs(s.commanded[0] - prev.commanded[0]), step + 1e-12);
    }
    prev = s;
  }
  unit.stop();
}

TEST(ControlUnit, ExchangeUnderLoadIsConsistent) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  LogSink sink;
  auto o = quietOptions(sink);
  o.robot_period = std::chrono::microseconds(500);
  o.phantom_period = std::chrono::microseconds(200);
  control::ControlUnit unit(setup, o);
  for (const model::Track& t : setup.tracks) unit.attachRobot(t.id, std::make_unique<RecordingRobot>(t));
  unit.attachPhantom(std::make_unique<CountingPhantom>());
  unit.attachPhantom(std::make_unique<CountingPhantom>());
  unit.start();
  std::atomic<bool> done{false};
  std::thread writer([&] {
    std::uint64_t n = 0;
    while (!done.load()) {
      for (const model::Track& t : setup.tracks) {
        kinematics::Joints q = t.home;
        q[5] += 1e-3 * static_cast<double>(n % 100);
        unit.command(t.id, q);
      }
      unit.setForce(0, kinematics::Vector3(1, 2, 3));
      ++n;
    }
  });
  std::atomic<int> torn{0};
  std::vector<std::thread> readers;
  for (int k = 0; k < 2; ++k) {
    readers.emplace_back([&] {
      std::uint64_t last_ticks[5] = {};
      std::uint64_t last_frame[2] = {};
      while (!done.load()) {
        for (std::size_t p = 0; p < 2; ++p) {
          const control::PhantomSample s = unit.phantom(p);
          for (double v : s.pose)
            if (v != static_cast<double>(s.frame)) torn.fetch_add(1);
          if (s.frame < last_frame[p]) torn.fetch_add(1);
          last_frame[p] = s.frame;
        }
        for (const model::Track& t : setup.tracks) {
          const control::RobotSample s = unit.robot(t.id);
          if (s.ticks < last_ticks[t.id]) torn.fetch_add(1);
          last_ticks[t.id] = s.ticks;
          if (std::abs(s.commanded[5] - t.home[5]) > 0.1 + 1e-9) torn.fetch_add(1);
        }
      }
    });
  }
  // At least 0.7 s and until every loop ran a few hundred times (a loaded machine or TSan is slower).
  const std::int64_t t0 = control::monotonicNs();
  auto enough = [&] {
    for (const model::Track& t : setup.tracks)
      if (unit.robot(t.id).ticks < 200) return false;
    return unit.phantom(0).frame > 200 && unit.phantom(1).frame > 200;
  };
  while ((control::monotonicNs() - t0 < 700000000LL || !enough()) && control::monotonicNs() - t0 < 20000000000LL)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  done.store(true);
  writer.join();
  for (auto& r : readers) r.join();
  unit.stop();
  EXPECT_EQ(torn.load(), 0);
  for (const model::Track& t : setup.tracks) EXPECT_GT(unit.robotPeriods(t.id).count, 100U);
  EXPECT_GT(unit.phantom(0).frame, 100U);
  EXPECT_GT(unit.phantomPeriods(0).count, 100U);
}

TEST(ControlUnit, FallsBackToSchedOtherWhenNotAskedOrNotPermitted) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  LogSink sink;
  auto o = quietOptions(sink);
  o.realtime = false;
  control::ControlUnit unit(setup, o);
  unit.attachRobot(1, std::make_unique<RecordingRobot>(setup.track(1)));
  unit.start();
  for (int i = 0; i < 500 && unit.robot(1).ticks < 10; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  unit.stop();
  EXPECT_EQ(unit.sched(), "other");
  const auto p = unit.robotPeriods(1);
  EXPECT_GT(p.count, 3U);
  // 3 ms for the 7.11 ms controller: never faster (a loaded machine makes it slower, so no upper bound here).
  EXPECT_GT(p.p50_ms, 1.0);
}

TEST(ControlUnit, RobotThreadPeriodFollowsTheControllerCycle) {
  EXPECT_EQ(control::robotThreadPeriod(std::chrono::microseconds(7110)), std::chrono::microseconds(3000));
  EXPECT_LT(control::robotThreadPeriod(std::chrono::microseconds(3500)), std::chrono::microseconds(1750));
  EXPECT_GE(control::robotThreadPeriod(std::chrono::microseconds(100)), std::chrono::microseconds(500));
}

// The recorder hosted by the unit: every tick of every robot thread is one stored sample of its track, with the
// measured joints, their tip pose and the current-activity annotation set from another thread.
TEST(ControlUnit, RecorderIsFedFromTheRobotThreads) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const auto db = std::filesystem::temp_directory_path() / ("aramis_cu_rec_" + std::to_string(::getpid()) + ".db");
  std::filesystem::remove(db);
  LogSink sink;
  std::uint64_t ticks[2] = {};
  storage::Id session = 0;
  {
    control::ControlUnit unit(setup, quietOptions(sink));
    unit.attachRobot(1, std::make_unique<RecordingRobot>(setup.track(1)));
    unit.attachRobot(2, std::make_unique<RecordingRobot>(setup.track(2)));
    storage::RecorderConfig rc;
    rc.url = "sqlite:" + db.string();
    rc.session.name = "control-unit";
    rc.tracks = {1, 2};
    unit.attachRecorder(std::make_unique<storage::Recorder>(rc));
    session = unit.recorder()->session();
    unit.setActivity(2);
    unit.start();
    for (int i = 0; i < 500 && unit.robot(2).ticks < 50; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    unit.stop();  // joins the loops, then drains the recorder
    ticks[0] = unit.robot(1).ticks;
    ticks[1] = unit.robot(2).ticks;
    const storage::RecorderCounters c = unit.recorder()->counters();
    EXPECT_EQ(c.lost, 0);
    EXPECT_EQ(c.generated, c.stored);
  }
  const auto store = storage::openStore("sqlite:" + db.string());
  for (int track = 1; track <= 2; ++track) {
    const auto rows = store->loadSamples(session, track);
    ASSERT_EQ(rows.size(), ticks[track - 1]) << "one sample per tick, track " << track;
    ASSERT_GT(rows.size(), 10U);
    const kinematics::ArmKinematics k = setup.track(track).kinematics();
    for (std::size_t i = 0; i < rows.size(); ++i) {
      ASSERT_EQ(rows[i].activity, 2);
      ASSERT_TRUE(rows[i].has_joints);
      if (i > 0) {
        ASSERT_GE(rows[i].t, rows[i - 1].t);
      }
      kinematics::ArmJoints q;
      for (int j = 0; j < kinematics::kRobotDof; ++j) q.robot[j] = rows[i].joints[j];
      const kinematics::Vector3 p = k.tipPose(q).translation();
      ASSERT_NEAR(rows[i].pose[0], p.x(), 1e-6);
      ASSERT_NEAR(rows[i].pose[1], p.y(), 1e-6);
      ASSERT_NEAR(rows[i].pose[2], p.z(), 1e-6);
    }
  }
  std::filesystem::remove(db);
}

// The instrument joints through the instrument interface (docs/control.md "Instruments"): a probe placed in the scene
// where the wrist of track 1 reaches only when it is bent. The robot joints alone (home, instrument straight) are
// free; the gate stops the wrist command before the instrument gets it.
TEST(ControlUnit, CollisionGateStopsAnInstrumentCommandThatCollides) {
  aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const model::InstrumentDescription& inst = setup.track(1).instrument;
  ASSERT_TRUE(inst.has_wrist);
  // Independently of the ControlUnit: the wrist box of track 1 at a bent wrist, from the collision model itself.
  hal::InstrumentServos bent;
  collision::TrackJoints joints{};
  bool placed = false;
  for (const double f : {0.9, -0.9, 0.6, -0.6}) {
    bent = {};
    bent.wrist_rad = f * (f > 0 ? inst.geometry.pitch.max_rad : -inst.geometry.pitch.min_rad);
    collision::SetUpCollisionModel probe_model(setup);
    joints = probe_model.homeJoints();
    joints[0].instrument = hal::armJoints(bent);
    probe_model.update(joints);
    for (const collision::WorldBox& b : probe_model.worldBoxes()) {
      // The instrument's wrist (the robot's wrist link has the same name).
      if (b.part.track != 1 || !probe_model.instrumentPart(b.part) || probe_model.partName(b.part) != "right.wrist")
        continue;
      // A 1 mm probe at an end of the bent wrist box, on its long axis.
      int axis = 0;
      b.box.half.maxCoeff(&axis);
      for (const double side : {1.0, -1.0}) {
        model::SceneBox probe;
        probe.name = "probe";
        probe.basis_T_box = kinematics::translation(b.box.center + side * b.box.axes.col(axis) * b.box.half[axis]);
        probe.half_extent_mm = kinematics::Vector3(1.0, 1.0, 1.0);
        aramis::model::SetUp with = setup;
        with.scene.push_back(probe);
        collision::SetUpCollisionModel check(with);
        if (!check.collides(check.homeJoints()) && check.collides(joints)) {
          setup = with;
          placed = true;
          break;
        }
      }
      break;
    }
    if (placed) break;
  }
  ASSERT_TRUE(placed) << "no wrist angle reaches a probe that the straight wrist misses";
  LogSink sink;
  control::ControlUnit unit(setup, quietOptions(sink));
  const std::vector<RecordingRobot*> robots = attachRecordingRobots(unit, setup);
  unit.attachInstrument(1, std::make_unique<hal::SimulatedInstrument>(setup.track(1).instrument));
  unit.useCollisionGate();
  unit.start();
  ASSERT_TRUE(waitFor([&] { return unit.robot(1).ticks > 10; }));
  EXPECT_FALSE(unit.emergencyStopped()) << unit.stopReason();
  unit.commandInstrument(1, bent);
  ASSERT_TRUE(waitFor([&] { return unit.emergencyStopped(); })) << "no stop on a colliding wrist command";
  unit.waitRobotsHalted();
  EXPECT_NE(unit.stopReason().find("predicted collision right.wrist / scene.probe"), std::string::npos)
      << unit.stopReason();
  const control::RobotSample s = unit.robot(1);
  for (int j = 0; j < kinematics::kRobotDof; ++j)
    EXPECT_EQ(s.commanded[static_cast<std::size_t>(j)], setup.track(1).home[j]) << "the robot joints never moved";
  ASSERT_TRUE(s.has_instrument);
  EXPECT_EQ(s.instrument_commanded[1], 0.0) << "the colliding wrist command was never given";
  const auto* sim = dynamic_cast<hal::SimulatedInstrument*>(unit.instrument(1));
  ASSERT_NE(sim, nullptr);
  EXPECT_EQ(sim->target().wrist_rad, 0.0);
  for (auto* r : robots) EXPECT_TRUE(r->end_sent.load());
  unit.stop();
}

// Commanded instrument joints reach the instrument from the robot thread; the measured ones come back in the
// samples and in every recorded row.
TEST(ControlUnit, RecordedSamplesCarryTheInstrumentJoints) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const auto db = std::filesystem::temp_directory_path() / ("aramis_cu_inst_" + std::to_string(::getpid()) + ".db");
  std::filesystem::remove(db);
  LogSink sink;
  const model::InstrumentDescription& inst = setup.track(1).instrument;
  hal::InstrumentServos cmd;
  cmd.shaft_roll_rad = 0.5 * inst.geometry.roll.max_rad;
  cmd.wrist_rad = 0.3 * inst.geometry.pitch.max_rad;
  cmd.finger1_rad = 0.4 * inst.geometry.yaw.max_rad;
  cmd.finger2_rad = 0.2 * inst.geometry.yaw.min_rad;
  storage::Id session = 0;
  control::RobotSample last;
  {
    control::ControlUnit unit(setup, quietOptions(sink));
    unit.attachRobot(1, std::make_unique<RecordingRobot>(setup.track(1)));
    unit.attachInstrument(1, std::make_unique<hal::SimulatedInstrument>(inst));
    storage::RecorderConfig rc;
    rc.url = "sqlite:" + db.string();
    rc.session.name = "instrument";
    rc.tracks = {1};
    unit.attachRecorder(std::make_unique<storage::Recorder>(rc));
    session = unit.recorder()->session();
    unit.start();
    unit.commandInstrument(1, cmd);
    const auto reached = [&] {
      const control::RobotSample s = unit.robot(1);
      return std::abs(s.instrument_measured[0] - cmd.shaft_roll_rad) < 1e-9 &&
             std::abs(s.instrument_measured[1] - cmd.wrist_rad) < 1e-9 &&
             std::abs(s.instrument_measured[2] - cmd.finger1_rad) < 1e-9 &&
             std::abs(s.instrument_measured[3] - cmd.finger2_rad) < 1e-9;
    };
    ASSERT_TRUE(waitFor(reached)) << "the instrument reaches its command";
    unit.stop();
    last = unit.robot(1);
  }
  ASSERT_TRUE(last.has_instrument);
  EXPECT_EQ(last.instrument_commanded[1], cmd.wrist_rad);
  const auto store = storage::openStore("sqlite:" + db.string());
  const auto rows = store->loadSamples(session, 1);
  ASSERT_EQ(rows.size(), last.ticks);
  ASSERT_GT(rows.size(), 2U);
  for (const auto& row : rows) ASSERT_TRUE(row.has_instrument);
  const storage::SampleRow& end = rows.back();
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(end.instrument[k], last.instrument_measured[k]) << "joint " << k;
  EXPECT_NE(rows.front().instrument[1], end.instrument[1]) << "the wrist moved during the recording";
  std::filesystem::remove(db);
}

}  // namespace
}  // namespace aramis::test
