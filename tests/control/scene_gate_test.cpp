// The user's scene objects in the teleoperation gate (control/scene_gate.hpp, docs/control.md "Scene objects in
// the gate"): the board hands the objects over intact (and merges what exceeds its capacity into a box that holds
// it all), a gate sees each publication at its next check without a restart, publications racing checks in other
// threads stay consistent (the suite also runs under ThreadSanitizer), and a ControlUnit streaming to a real
// aramis-simrobot stops before the instrument is driven into an object published while it runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <thread>

#include "aramis/control/scene_gate.hpp"
#include "aramis/hal/melfa/mitsubishi_6sl.hpp"
#include "hal_test_support.hpp"
#include "test_support.hpp"

namespace aramis::test {
namespace {

using collision::SceneObject;

SceneObject cubeAt(const std::string& name, const kinematics::Vector3& centre, double half) {
  collision::Obb box;
  box.center = centre;
  box.half = kinematics::Vector3::Constant(half);
  return {name, box};
}

// Where a part of track `track` lies at `joints` (the bare set-up's model).
collision::Obb partBox(const aramis::model::SetUp& setup, const collision::TrackJoints& joints, int track,
                       const std::string& part) {
  collision::SetUpCollisionModel model(setup);
  model.update(joints);
  const std::vector<collision::PartShape> parts =
      collision::armParts(setup.track(track).robot, setup.track(track).instrument);
  const auto it = std::find_if(parts.begin(), parts.end(), [&](const auto& p) { return p.name == part; });
  return model.worldBox({track, static_cast<int>(it - parts.begin())}).box;
}

// The first robot link box of track 1 (armParts lists the robot's boxes before the instrument's).
std::string firstLink(const aramis::model::SetUp& setup) {
  return collision::armParts(setup.track(1).robot, setup.track(1).instrument).front().name;
}

TEST(SceneGate, TheBoardHandsTheObjectsOverIntact) {
  control::SceneObstacleBoard board;
  Random rnd(21);
  std::vector<SceneObject> objects;
  for (int i = 0; i < 10; ++i) {
    SceneObject o = cubeAt("object_" + std::to_string(i), rnd.unitVector() * rnd.uniform(0, 1000), rnd.uniform(1, 50));
    o.box.axes = rnd.rotation().toRotationMatrix();
    objects.push_back(o);
  }
  objects.push_back(cubeAt(std::string(60, 'n'), kinematics::Vector3::Zero(), 1.0));  // a long name is cut
  const std::uint64_t before = board.version();
  board.publish(objects);
  EXPECT_EQ(board.version(), before + 1);
  std::vector<SceneObject> read;
  std::uint64_t version = 0;
  ASSERT_TRUE(board.tryRead(read, version));
  EXPECT_EQ(version, board.version());
  ASSERT_EQ(read.size(), objects.size());
  for (std::size_t i = 0; i + 1 < objects.size(); ++i) EXPECT_TRUE(read[i] == objects[i]) << i;
  EXPECT_EQ(read.back().name, std::string(control::SceneObstacleBoard::kNameLength, 'n'));
}

TEST(SceneGate, ObjectsBeyondTheCapacityAreMergedIntoABoxHoldingThemAll) {
  Random rnd(22);
  std::vector<SceneObject> objects;
  const std::size_t n = control::SceneObstacleBoard::kCapacity + 6;
  for (std::size_t i = 0; i < n; ++i) {
    SceneObject o = cubeAt("o" + std::to_string(i), rnd.unitVector() * rnd.uniform(0, 1000), rnd.uniform(1, 50));
    o.box.axes = rnd.rotation().toRotationMatrix();
    objects.push_back(o);
  }
  control::SceneObstacleBoard board;
  board.publish(objects);
  std::vector<SceneObject> read;
  std::uint64_t version = 0;
  ASSERT_TRUE(board.tryRead(read, version));
  ASSERT_EQ(read.size(), control::SceneObstacleBoard::kCapacity);
  for (std::size_t i = 0; i + 1 < read.size(); ++i) EXPECT_TRUE(read[i] == objects[i]);
  EXPECT_EQ(read.back().name, "merged");
  for (std::size_t i = read.size() - 1; i < n; ++i)
    for (const kinematics::Vector3& c : objects[i].box.corners()) EXPECT_TRUE(read.back().box.contains(c, 1e-9)) << i;
}

TEST(SceneGate, AGateSeesEachPublicationAtItsNextCheck) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  collision::SetUpCollisionModel bare(setup);
  const collision::TrackJoints home = bare.homeJoints();
  ASSERT_FALSE(bare.collides(home));
  const collision::Obb link = partBox(setup, home, 1, firstLink(setup));
  auto board = std::make_shared<control::SceneObstacleBoard>();
  control::SceneCollisionGate gate(std::make_shared<const aramis::model::SetUp>(setup), board);
  EXPECT_EQ(gate.check(home), "");
  board->publish({cubeAt("cube_1", link.center, 5.0)});
  const std::string why = gate.check(home);
  EXPECT_NE(why.find("scene.cube_1"), std::string::npos) << why;
  EXPECT_EQ(gate.objectCount(), 1U);
  board->publish({cubeAt("cube_1", link.center + kinematics::Vector3(0, 5000, 0), 5.0)});
  EXPECT_EQ(gate.check(home), "") << "moved away";
  board->publish({});
  EXPECT_EQ(gate.check(home), "");
  EXPECT_EQ(gate.objectCount(), 0U);
}

TEST(SceneGate, PublicationsRacingChecksInOtherThreadsStayConsistent) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  collision::SetUpCollisionModel bare(setup);
  const collision::TrackJoints home = bare.homeJoints();
  const collision::Obb link = partBox(setup, home, 1, firstLink(setup));
  auto board = std::make_shared<control::SceneObstacleBoard>();
  const control::GateFactory factory = control::sceneCollisionGates(setup, board);
  std::atomic<bool> done{false};
  std::atomic<int> bad{0}, hits{0};
  std::vector<std::thread> readers;
  for (int r = 0; r < 3; ++r)
    readers.emplace_back([&] {
      const std::unique_ptr<control::CycleGate> gate = factory();
      while (!done.load(std::memory_order_acquire)) {
        const std::string why = gate->check(home);
        if (why.empty()) continue;
        if (why.find("scene.on_link") == std::string::npos) ++bad;  // only the object on the link may collide
        ++hits;
      }
    });
  for (int i = 0; i < 400; ++i) {
    board->publish(
        {cubeAt(i % 2 ? "on_link" : "away", i % 2 ? link.center : link.center + kinematics::Vector3(0, 5000, 0), 5.0)});
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  done.store(true, std::memory_order_release);
  for (std::thread& t : readers) t.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_GT(hits.load(), 0) << "the readers saw the object on the link at least once";
}

// Track 1 streams to a real simulated controller; the instrument shaft is driven through a cube published while
// the unit runs: the gate stops before a command that reaches it is sent.
TEST(SceneGate, AControlUnitStopsBeforeTheInstrumentMeetsAPublishedObject) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  collision::SetUpCollisionModel bare(setup);
  const collision::TrackJoints home = bare.homeJoints();
  // A J1 move of track 1 free of the other arms all the way (the bare model, sampled finely).
  double delta = 0.0;
  for (const double d : {0.15, -0.15, 0.1, -0.1, 0.06, -0.06}) {
    bool free = true;
    for (int k = 0; k <= 200 && free; ++k) {
      collision::TrackJoints q = home;
      q[0].robot[0] += d * k / 200.0;
      free = setup.track(1).robot.chain.withinLimits(q[0].robot) && !bare.collides(q);
    }
    if (free) {
      delta = d;
      break;
    }
  }
  ASSERT_NE(delta, 0.0) << "no free J1 move of track 1";
  collision::TrackJoints mid = home, target = home;
  mid[0].robot[0] += 0.5 * delta;
  target[0].robot[0] += delta;
  const SceneObject cube = cubeAt("cube_1", partBox(setup, mid, 1, "shaft").center, 15.0);
  collision::SetUpCollisionModel with(collision::withSceneObjects(setup, {cube}));
  ASSERT_TRUE(with.collides(mid));
  ASSERT_FALSE(with.collides(home)) << "the cube must be on the way, not at the start";
  ASSERT_FALSE(with.collides(target));

  LogSink sink;
  control::ControlUnitOptions options;
  options.realtime = false;
  options.lock_memory = false;
  options.log = sink.fn();
  control::ControlUnit unit(setup, options);
  const model::Track& t = setup.track(1);
  Sim sim(homeArgs(t));
  auto link = connectedLink(t, sim, sink);
  unit.attachRobot(1, std::move(link));
  auto board = std::make_shared<control::SceneObstacleBoard>();
  unit.setGate(control::sceneCollisionGates(setup, board));
  unit.start();
  ASSERT_TRUE(waitFor([&] { return unit.robot(1).controller_cycle >= 10; }));
  board->publish({cube});  // while the unit runs
  unit.command(1, target[0].robot);
  ASSERT_TRUE(waitFor([&] { return unit.emergencyStopped(); }, std::chrono::milliseconds(10000)))
      << "the robot went through the cube";
  unit.waitRobotsHalted();
  EXPECT_NE(unit.stopReason().find("scene.cube_1"), std::string::npos) << unit.stopReason();
  collision::TrackJoints sent = home;
  const control::RobotSample s = unit.robot(1);
  for (int j = 0; j < 6; ++j) sent[0].robot[j] = s.commanded[static_cast<std::size_t>(j)];
  EXPECT_FALSE(with.collides(sent)) << "what was sent last is clear of the cube";
  EXPECT_GT(std::abs(sent[0].robot[0] - home[0].robot[0]), 0.1 * std::abs(delta)) << "it did move towards it";
  unit.stop();
}

}  // namespace
}  // namespace aramis::test
