// The knot on a foot switch, live (docs/teleop.md "The knot on a foot switch", thesis 5.7.6): a knot skill learnt
// from a synthesized demonstration; the instruments stand where that demonstration began (the set-up's home
// postures put them there); the console runs on real aramis-simrobot processes with the simulated force chain
// (aramis-simamp -> aramis-forced -> UDP) measuring 3 N on every instrument. The skill pedal instantiates at the
// held tips, the preview waits for the pedal, the run moves the robots along the plan (their measured joints follow
// the commands), each pull's gripper opens on the measured force before the plan's own opening, and afterwards the
// masters align and drive again. A refusal (an obstacle on the learned goal) hands back at once with the reason.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

#include "apply_support.hpp"
#include "aramis/control/control_unit.hpp"
#include "aramis/control/live_console.hpp"
#include "aramis/hal/simulated_pedals.hpp"
#include "aramis/hal/simulated_phantom.hpp"
#include "aramis/model/phantom_description.hpp"
#include "hal_test_support.hpp"  // waitFor

namespace aramis::test {
namespace {

namespace at = skill::apply_test;
using namespace std::chrono_literals;

// A stylus held still at the orientation the test sets (any thread).
struct HeldStylus {
  std::mutex mutex;
  kinematics::Matrix3 r = kinematics::Matrix3::Identity();
  void set(const kinematics::Matrix3& to) {
    const std::lock_guard<std::mutex> lock(mutex);
    r = to;
  }
  hal::StylusSample sample() {
    const std::lock_guard<std::mutex> lock(mutex);
    kinematics::Transform pose = kinematics::Transform::Identity();
    pose.linear() = r;
    hal::StylusSample s;
    s.pose = pose;
    return s;
  }
};

std::unique_ptr<hal::SimulatedPhantom> heldMaster(const std::string& name, std::shared_ptr<HeldStylus> held) {
  hal::SimulatedPhantomConfig c;
  c.name = name;
  c.geometry = model::loadPhantomGeometry(model::resolveModel("phantoms", "premium15"));
  c.workspace_center_mm = hal::defaultWorkspaceCenter(c.geometry);
  return std::make_unique<hal::SimulatedPhantom>(c, [held](double) { return held->sample(); });
}

struct Console {
  model::SetUp setup;
  teleop::Program program;
  std::unique_ptr<control::TeleopLink> link;
  hal::MemoryFootPedals pedals{hal::consolePedals()};
  std::array<std::shared_ptr<HeldStylus>, 2> styli{std::make_shared<HeldStylus>(), std::make_shared<HeldStylus>()};
  std::unique_ptr<control::LiveConsole> live;

  Console(const at::LearnedSkill& learned, const at::SceneSpec& scene,
          const std::vector<model::SceneObstacle>& obstacles)
      : setup(at::setupWithHomesAt(scene)),
        program(teleop::Program::loadNamedWithPatch("two-arms-manual",
                                                    {{"pedals", {{"skill", "skill"}, {"snap", "snap"}}},
                                                     {"skill", {{"task", "knot-tying"}}},
                                                     // "measure forces" off: the run measures them anyway
                                                     {"options", {{"measure_forces", false}}},
                                                     {"move_in_s", 0.5}},
                                                    "the live skill test")) {
    teleop::TeleopSession probe(setup, program, 1000.0);
    control::TeleopLinkOptions lo;
    lo.initial = probe.startPostures();
    lo.forces = true;
    lo.force_profile = "constant:0,0,3";  // 3 N along z of every gauge frame: above the learned force
    lo.phantoms.push_back(heldMaster("phantom-right", styli[0]));
    lo.phantoms.push_back(heldMaster("phantom-left", styli[1]));
    link = std::make_unique<control::TeleopLink>(setup, std::move(lo));
    control::LiveConsoleOptions o;
    o.pedals = {&pedals};
    o.loop.realtime = false;
    control::SkillBinding b;
    b.task = learned.task;
    b.knowledge = learned.knowledge;
    b.settings = learned.settings;
    b.setup = setup;
    b.obstacles = obstacles;
    o.skill = std::move(b);
    live = std::make_unique<control::LiveConsole>(setup, program, link->unit(), o);
  }
  ~Console() {
    live.reset();
    link->stop();
  }
  teleop::TeleopOutput out() const { return live->loop().snapshot().out; }
  void press(const std::string& pedal) {
    pedals.set(pedal, true);
    std::this_thread::sleep_for(20ms);
    pedals.set(pedal, false);
    std::this_thread::sleep_for(20ms);
  }
  void operate() {
    live->start();
    ASSERT_TRUE(waitFor([&] { return out().phase == teleop::SessionPhase::Ready; }, 20s)) << toString(out().phase);
    press("startstop");
    ASSERT_TRUE(waitFor([&] { return out().phase == teleop::SessionPhase::Operating; }, 5s));
  }
};

class LiveSkill : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(at::tempDir("live_skill"));
    learned_ = new at::LearnedSkill(at::learnKnot(*dir_, 1));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete learned_;
    delete dir_;
  }
  static std::filesystem::path* dir_;
  static at::LearnedSkill* learned_;
};
std::filesystem::path* LiveSkill::dir_ = nullptr;
at::LearnedSkill* LiveSkill::learned_ = nullptr;

TEST_F(LiveSkill, TheKnotOnTheSkillPedalRunsOnTheRobotsOpensOnForceAndHandsBackInSnapMode) {
  const at::SceneSpec scene = at::demoScene(learned_->first_demo);
  Console c(*learned_, scene, {});
  c.operate();
  const teleop::TeleopOutput held = c.out();
  c.press("skill");
  ASSERT_TRUE(waitFor([&] { return c.out().skill.state == teleop::SkillState::Preview; }, 60s))
      << c.live->skill()->status();
  EXPECT_NE(c.live->skill()->status().find("preview"), std::string::npos) << c.live->skill()->status();
  const auto result = c.live->skill()->result();
  ASSERT_TRUE(result && result->ok);
  const teleop::SkillPlan plan = control::skillPlan(*result, learned_->task, learned_->settings);
  ASSERT_EQ(plan.releases(), 2U) << "the knot's two pulls (1.5 and 2.4) open on force";
  for (int id : {1, 2}) {
    const kinematics::Vector3 now = c.out().tracks[static_cast<std::size_t>(id - 1)].basis_T_tip.translation();
    EXPECT_LT((now - held.tracks[static_cast<std::size_t>(id - 1)].basis_T_tip.translation()).norm(), 1e-6)
        << "the preview holds track " << id;
    EXPECT_LT((plan.track(id)->tip.front().translation() - now).norm(), 1e-3) << "the plan starts at track " << id;
  }
  c.press("skill");
  ASSERT_TRUE(waitFor([&] { return c.out().skill.state == teleop::SkillState::Running; }, 2s));
  // While it runs, the robots' measured joints follow the commands: they trail the session's command by the
  // pipeline (taken at the robot thread's next tick, reported one controller cycle later), at most two controller
  // cycles at the joint's speed limit.
  double worst_deg = 0.0, worst_ratio = 0.0;
  int samples = 0;
  const bool ended = waitFor(
      [&] {
        const teleop::TeleopOutput o = c.out();
        if (o.skill.state != teleop::SkillState::Running) return true;
        for (int id : {1, 2, 3}) {
          const control::RobotSample r = c.link->unit().robot(id);
          const kinematics::Joints& commanded = o.tracks[static_cast<std::size_t>(id - 1)].joints.robot;
          const aramis::model::Track& t = c.setup.track(id);
          for (int j = 0; j < 6; ++j) {
            const double lag = 2.0 * t.robot.chain.limits(j).max_speed_rad_s * t.robot.controller_cycle_s;
            const double error = std::abs(r.measured[static_cast<std::size_t>(j)] - commanded[j]);
            worst_deg = std::max(worst_deg, kinematics::rad2deg(error));
            worst_ratio = std::max(worst_ratio, error / lag);
          }
        }
        ++samples;
        return false;
      },
      std::chrono::milliseconds(static_cast<int>(1000.0 * plan.duration()) + 20000));
  ASSERT_TRUE(ended) << "the run ends";
  const teleop::SkillStatus st = c.out().skill;
  EXPECT_EQ(st.last_end, teleop::SkillEnd::Completed) << c.live->skill()->status();
  EXPECT_GT(samples, 100);
  EXPECT_LT(worst_ratio, 1.0) << "the robots follow the skill (" << worst_deg << " deg at worst)";
  ASSERT_EQ(st.release_count, 2);
  for (int i = 0; i < 2; ++i) {
    const teleop::ReleaseOutcome& r = st.releases[static_cast<std::size_t>(i)];
    const teleop::SkillRelease& planned = plan.track(r.track)->releases.front();
    EXPECT_TRUE(r.done && r.by_force) << "track " << r.track;
    EXPECT_NEAR(r.force_n, 3.0, 0.2) << "the measured force";
    EXPECT_LT(r.at_s, static_cast<double>(planned.open) * plan.cycle_s) << "before the plan's own opening";
  }
  std::printf("live knot: instantiated in %.0f ms, %.1f s run, robots within %.2f deg of the commands over %d polls\n",
              result->timing_ms.count("total") ? result->timing_ms.at("total") : -1.0, plan.duration(), worst_deg,
              samples);
  for (int i = 0; i < st.release_count; ++i)
    std::printf("  track %d opened at %.2f s on %.2f N (the plan at %.2f s)\n",
                st.releases[static_cast<std::size_t>(i)].track, st.releases[static_cast<std::size_t>(i)].at_s,
                st.releases[static_cast<std::size_t>(i)].force_n,
                static_cast<double>(plan.track(st.releases[static_cast<std::size_t>(i)].track)->releases.front().open) *
                    plan.cycle_s);
  EXPECT_TRUE(waitFor([&] { return c.live->skill()->status().find("completed") != std::string::npos; }, 2s))
      << c.live->skill()->status();
  EXPECT_NE(c.live->skill()->status().find("on force"), std::string::npos) << c.live->skill()->status();
  // Handed back in snap mode: the masters align with their instruments first (the styli held as the instruments
  // now stand), then clutch in.
  const teleop::TeleopOutput after = c.out();
  for (std::size_t m = 0; m < 2; ++m) {
    EXPECT_TRUE(after.snap[m] == teleop::SnapState::Aligning || after.snap[m] == teleop::SnapState::Engaged);
    c.styli[m]->set(c.program.mapping.basis_R_phantom.transpose() * after.tracks[m].basis_T_tip.linear() *
                    teleop::stylusToInstrumentRotation().transpose());
  }
  EXPECT_TRUE(waitFor(
      [&] {
        const teleop::TeleopOutput o = c.out();
        return o.snap[0] == teleop::SnapState::Engaged && o.snap[1] == teleop::SnapState::Engaged;
      },
      10s))
      << toString(c.out().snap[0]) << " / " << toString(c.out().snap[1]);
  EXPECT_FALSE(c.link->unit().emergencyStopped());
  EXPECT_EQ(c.live->skill()->instantiations(), 1U);
}

TEST_F(LiveSkill, ARefusalHandsBackAtOnceWithTheReason) {
  const at::SceneSpec scene = at::demoScene(learned_->first_demo);
  // The task frame of the tips as the session holds them: the home postures with the instruments' joints at 0.
  const aramis::model::SetUp setup = at::setupWithHomesAt(scene);
  std::array<kinematics::Vector3, 2> home;
  for (int id : {1, 2}) {
    kinematics::ArmJoints q;
    q.robot = setup.track(id).home;
    const kinematics::Transform tip = setup.track(id).kinematics().tipPose(q);
    home[static_cast<std::size_t>(id - 1)] = tip.translation();
  }
  const Eigen::Isometry3d frame = at::frameOf(home[0], home[1]);
  const at::Vec goal = at::learnedPath(learned_->knowledge.at("tasklets").at("1.3"), frame).back();
  model::SceneObstacle on_goal;  // a 4 mm ball on the learned end of the winding
  on_goal.center_mm = goal;
  on_goal.radius_mm = 4.0;
  Console c(*learned_, scene, {on_goal});
  c.operate();
  c.press("skill");
  ASSERT_TRUE(waitFor([&] { return c.live->skill()->generation() > 0; }, 60s));
  ASSERT_TRUE(waitFor([&] { return c.out().skill.state == teleop::SkillState::None; }, 2s))
      << c.live->skill()->status();
  EXPECT_EQ(c.out().skill.last_end, teleop::SkillEnd::Refused);
  const std::string status = c.live->skill()->status();
  EXPECT_NE(status.find("refused"), std::string::npos) << status;
  EXPECT_NE(status.find(c.live->skill()->result()->reason), std::string::npos) << status;
  EXPECT_NE(status.find("1.3"), std::string::npos) << "names the tasklet: " << status;
  EXPECT_TRUE(waitFor([&] { return c.out().snap[0] == teleop::SnapState::Engaged; }, 10s));
}

}  // namespace
}  // namespace aramis::test
