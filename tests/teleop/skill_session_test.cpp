// The skill pedal in the running session (docs/teleop.md "The knot on a foot switch", thesis 5.7.6): the request
// lets go of the masters and holds the instruments, whatever the styli do; the preview waits for the pedal; the
// run plays the plan through trocar and robot IK (the joints' forward kinematics put the tips on the plan), opens a
// pull's gripper on the measured force, and hands back in snap mode: each master aligns, then drives again.
// Cancelling, refusals, a plan that starts elsewhere, an unreachable pose and the emergency stop end it safely.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "aramis/teleop/teleop_session.hpp"
#include "teleop_test_support.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::teleop;

namespace {

using test::defaultSetup;
using test::kRate;

Program skillProgram() {
  return Program::loadNamedWithPatch(
      "two-arms-manual",
      {{"pedals", {{"skill", "skill"}, {"snap", "snap"}}}, {"skill", {{"task", "knot-tying"}}}, {"move_in_s", 0.3}},
      "the skill test");
}

class SkillRun {
 public:
  explicit SkillRun(const Program& program = skillProgram())
      : program_(program), session_(defaultSetup(), program_, kRate) {}

  void operate() {
    session_.start(t_);
    run(program_.move_in_s + 0.01);
    ASSERT_EQ(session_.phase(), SessionPhase::Ready);
    press(kStartStop);
    ASSERT_EQ(session_.phase(), SessionPhase::Operating);
    run(0.05);
    ASSERT_EQ(session_.last().snap[0], SnapState::Engaged);
  }
  void press(PedalRole role) {
    pedals[role] = true;
    run(0.002);
    pedals[role] = false;
    run(0.002);
  }
  void run(double seconds, const std::function<bool(const TeleopOutput&)>& each = {}) {
    const double end = t_ + seconds;
    for (; t_ < end - 1e-12; t_ += 1.0 / kRate) {
      ConsoleInput in;
      in.t_s = t_;
      for (std::size_t m = 0; m < 2; ++m) in.masters[m] = {true, stylus[m](t_), false};
      in.pedals = pedals;
      if (force) in.gauge_force_n = force(session_.last());
      const TeleopOutput& out = session_.step(in);
      if (each && !each(out)) return;
    }
  }
  kinematics::Vector3 tip(int id) const {
    return session_.last().tracks[static_cast<std::size_t>(id - 1)].basis_T_tip.translation();
  }
  TeleopSession& session() { return session_; }
  double time() const { return t_; }

  // Each master's stylus over time.
  std::array<std::function<kinematics::Transform(double)>, 2> stylus{
      [](double) { return kinematics::Transform::Identity(); },
      [](double) { return kinematics::Transform::Identity(); }};
  // Both styli held still, each as its instrument is turned now (snap mode then clutches in at once).
  void holdStyliAligned() {
    for (std::size_t m = 0; m < 2; ++m) {
      kinematics::Transform s = kinematics::Transform::Identity();
      s.linear() = program_.mapping.basis_R_phantom.transpose() * session_.last().tracks[m].basis_T_tip.linear() *
                   stylusToInstrumentRotation().transpose();
      stylus[m] = [s](double) { return s; };
    }
  }
  std::function<std::array<std::optional<kinematics::Vector3>, kMaxTracks>(const TeleopOutput&)> force;
  std::array<bool, kPedalRoles> pedals{};

 private:
  Program program_;
  TeleopSession session_;
  double t_ = 0.0;
};

// A plan from where tracks 1 and 2 stand: each tip loops a circle of `radius` mm in 2 s (turning its jaw a little),
// then track 1 pulls 8 mm (10 with the elongation) along -x and opens, closing first.
SkillPlan circlePlan(const TeleopOutput& now, double radius, double turn_rad = 0.2, double cycle = 0.005) {
  SkillPlan plan;
  plan.task = "circle";
  plan.cycle_s = cycle;
  const std::size_t loop = static_cast<std::size_t>(2.0 / cycle), pull = static_cast<std::size_t>(1.0 / cycle);
  for (int id : {1, 2}) {
    SkillTrackPlan t;
    t.track = id;
    const kinematics::Transform start = now.tracks[static_cast<std::size_t>(id - 1)].basis_T_tip;
    for (std::size_t i = 0; i < loop; ++i) {
      const double a = 2.0 * kinematics::kPi * static_cast<double>(i) / static_cast<double>(loop);
      kinematics::Transform x = start;
      x.translation() += radius * kinematics::Vector3(std::cos(a) - 1.0, std::sin(a), 0.0);
      x.linear() =
          start.linear() * Eigen::AngleAxisd(turn_rad * std::sin(a), kinematics::Vector3::UnitZ()).toRotationMatrix();
      t.tip.push_back(x);
      t.grip.push_back(1.0);
    }
    SkillRelease r;
    r.tasklet = std::to_string(id) + ".5";
    r.begin = t.tip.size();
    for (std::size_t i = 1; i <= pull; ++i) {
      kinematics::Transform x = start;
      x.translation() += kinematics::Vector3(-10.0 * static_cast<double>(i) / static_cast<double>(pull), 0, 0);
      t.tip.push_back(x);
      t.grip.push_back(i == pull ? 0.0 : 1.0);
    }
    r.open = t.tip.size() - 1;
    r.end = r.open;
    r.force_n = 1.5;
    if (id == 1) t.releases.push_back(r);
    plan.tracks.push_back(std::move(t));
  }
  return plan;
}

TEST(SkillSession, TheSkillPedalHoldsThePreviewWaitsAndTheRunFollowsThePlanThenTheMastersAlign) {
  SkillRun r;
  r.operate();
  const TeleopOutput before = r.session().last();
  r.press(kSkill);
  ASSERT_EQ(r.session().last().skill.state, SkillState::Requested);
  const std::uint32_t request = r.session().last().skill.request;
  // The styli move: nothing follows while the skill has the instruments.
  for (auto& s : r.stylus)
    s = [](double t) { return kinematics::translation(kinematics::Vector3(20.0 * std::sin(t), 15.0, -10.0)); };
  r.run(0.3, [&](const TeleopOutput& out) {
    EXPECT_EQ(out.snap[0], SnapState::Disconnected);
    for (int id : {1, 2}) {
      EXPECT_LT((out.tracks[static_cast<std::size_t>(id - 1)].basis_T_tip.translation() -
                 before.tracks[static_cast<std::size_t>(id - 1)].basis_T_tip.translation())
                    .norm(),
                1e-9);
      EXPECT_EQ(out.master_force_n[static_cast<std::size_t>(id - 1)].norm(), 0.0);
    }
    return true;
  });
  const auto plan = std::make_shared<const SkillPlan>(circlePlan(r.session().last(), 6.0));
  EXPECT_FALSE(r.session().offerSkill(request + 1, plan)) << "a stale request";
  ASSERT_TRUE(r.session().offerSkill(request, plan));
  r.run(0.2);
  ASSERT_EQ(r.session().last().skill.state, SkillState::Preview);
  EXPECT_NEAR(r.session().last().skill.duration_s, plan->duration(), 1e-12);
  EXPECT_LT((r.tip(1) - before.tracks[0].basis_T_tip.translation()).norm(), 1e-9) << "the preview holds";
  // A thread that tightens once track 1 has pulled 4 mm: the gripper opens there, not at the end of the pull.
  const kinematics::Vector3 start1 = plan->tracks[0].tip.front().translation();
  r.force = [&](const TeleopOutput& out) {
    std::array<std::optional<kinematics::Vector3>, kMaxTracks> f{};
    const double pulled = (start1 - out.tracks[0].basis_T_tip.translation()).x();
    f[0] = kinematics::Vector3(std::max(0.0, pulled - 4.0) * 2.0, 0, 0);
    return f;
  };
  r.press(kSkill);
  ASSERT_EQ(r.session().last().skill.state, SkillState::Running);
  const std::array<kinematics::ArmKinematics, 2> k{defaultSetup().track(1).kinematics(),
                                                   defaultSetup().track(2).kinematics()};
  double skill_t = r.session().last().skill.time_s, opened_pulled = -1.0;
  int cycles = 0;
  r.run(plan->duration() + 2.0, [&](const TeleopOutput& out) {
    if (out.skill.state != SkillState::Running) return false;
    ++cycles;
    EXPECT_GT(out.skill.time_s, skill_t);
    skill_t = out.skill.time_s;
    EXPECT_FALSE(out.flags.collision_blocked);
    for (int id : {1, 2}) {
      const TrackCommand& tc = out.tracks[static_cast<std::size_t>(id - 1)];
      EXPECT_TRUE(tc.skill);
      EXPECT_FALSE(tc.driven) << "no master drives during the run";
      const kinematics::Transform fk = k[static_cast<std::size_t>(id - 1)].tipPose(tc.joints);
      EXPECT_LT((fk.translation() - tc.basis_T_tip.translation()).norm(), 1e-6) << "the joints put the tip there";
      const double u = std::min(out.skill.time_s / plan->cycle_s, static_cast<double>(plan->samples() - 1));
      const auto i = static_cast<std::size_t>(u);
      const SkillTrackPlan& tp = plan->tracks[static_cast<std::size_t>(id - 1)];
      const bool in_pull = !tp.releases.empty() && i >= tp.releases[0].begin;
      if (!in_pull) {
        const std::size_t j = std::min(i + 1, tp.tip.size() - 1);
        EXPECT_LT((fk.translation() - tp.tip[i].translation()).norm(),
                  (tp.tip[j].translation() - tp.tip[i].translation()).norm() + 1e-6)
            << "on the plan, between its samples, track " << id;
      }
    }
    if (opened_pulled < 0.0 && out.tracks[0].grip == 0.0) opened_pulled = (start1 - r.tip(1)).x();
    return true;
  });
  const SkillStatus& st = r.session().last().skill;
  EXPECT_EQ(st.state, SkillState::None);
  EXPECT_EQ(st.last_end, SkillEnd::Completed);
  EXPECT_GT(cycles, static_cast<int>(plan->duration() * kRate) - 5);
  ASSERT_EQ(st.release_count, 1);
  EXPECT_TRUE(st.releases[0].by_force);
  EXPECT_GE(st.releases[0].force_n, 1.5);
  EXPECT_NEAR(opened_pulled, 4.75, 0.05) << "opened where the thread reached 1.5 N (4 mm slack + 0.75 mm)";
  // Hand back: both masters align with their instruments (at rest, the wrist turns), then drive again.
  EXPECT_EQ(r.session().last().snap[0], SnapState::Aligning);
  r.force = {};
  r.holdStyliAligned();
  double engaged_at = -1.0;
  r.run(3.0, [&](const TeleopOutput& out) {
    if (out.snap[0] != SnapState::Engaged || out.snap[1] != SnapState::Engaged) return true;
    engaged_at = out.t_s;
    return false;
  });
  ASSERT_GE(engaged_at, 0.0) << "the masters clutch in after the skill";
  const kinematics::Vector3 handed = r.tip(1);
  const double t0 = r.time();
  const kinematics::Transform held_stylus = r.stylus[0](t0);
  r.stylus[0] = [t0, held_stylus](double t) {
    return kinematics::translation(kinematics::Vector3(0, 0, 20.0 * (t - t0))) * held_stylus;
  };
  r.run(0.4);
  EXPECT_GT((r.tip(1) - handed).norm(), 2.0) << "the master drives its instrument again";
}

TEST(SkillSession, SnapOrClutchCancelRefusalsHandBackAndAMovedStartIsNotRun) {
  SkillRun r;
  r.operate();
  // Cancelled while it is being instantiated (the snap pedal), and in the preview (the clutch).
  for (const bool offered : {false, true}) {
    r.press(kSkill);
    const std::uint32_t request = r.session().last().skill.request;
    if (offered) {
      ASSERT_TRUE(
          r.session().offerSkill(request, std::make_shared<const SkillPlan>(circlePlan(r.session().last(), 5.0))));
      r.run(0.01);
      ASSERT_EQ(r.session().last().skill.state, SkillState::Preview);
    }
    // The styli turned 45 deg away from their instruments: snap mode aligns them before they drive.
    for (std::size_t m = 0; m < 2; ++m) {
      const kinematics::Transform away(
          Eigen::AngleAxisd(kinematics::deg2rad(45.0), kinematics::Vector3(1, 1, 0).normalized()));
      r.stylus[m] = [away](double) { return away; };
    }
    r.press(offered ? kClutch : kSnap);
    EXPECT_EQ(r.session().last().skill.state, SkillState::None);
    EXPECT_EQ(r.session().last().skill.last_end, SkillEnd::Cancelled);
    EXPECT_EQ(r.session().last().snap[0], SnapState::Aligning);
    r.holdStyliAligned();
    EXPECT_FALSE(
        r.session().offerSkill(request, std::make_shared<const SkillPlan>(circlePlan(r.session().last(), 5.0))))
        << "too late";
    r.run(0.1);
    ASSERT_EQ(r.session().last().snap[0], SnapState::Engaged);
  }
  r.press(kSkill);
  r.session().refuseSkill(r.session().last().skill.request);
  r.run(0.01);
  EXPECT_EQ(r.session().last().skill.last_end, SkillEnd::Refused);
  EXPECT_EQ(r.session().last().skill.state, SkillState::None);
  r.holdStyliAligned();
  r.run(0.1);
  ASSERT_EQ(r.session().last().snap[0], SnapState::Engaged);
  // A plan that starts 3 mm from where the instrument holds is not run.
  r.press(kSkill);
  SkillPlan moved = circlePlan(r.session().last(), 5.0);
  for (kinematics::Transform& x : moved.tracks[1].tip) x.translation() += kinematics::Vector3(0, 3.0, 0);
  ASSERT_TRUE(r.session().offerSkill(r.session().last().skill.request, std::make_shared<const SkillPlan>(moved)));
  r.run(0.01);
  const kinematics::Vector3 held = r.tip(2);
  r.press(kSkill);
  EXPECT_EQ(r.session().last().skill.last_end, SkillEnd::Moved);
  EXPECT_EQ(r.session().last().skill.end_track, 2);
  EXPECT_LT((r.tip(2) - held).norm(), 1e-9);
}

TEST(SkillSession, AnUnreachablePoseStopsTheRunWhereItIsAndTheEstopEndsIt) {
  SkillRun r;
  r.operate();
  r.press(kSkill);
  SkillPlan far = circlePlan(r.session().last(), 5.0);
  for (std::size_t i = 100; i < far.tracks[0].tip.size(); ++i)
    far.tracks[0].tip[i].translation() += kinematics::Vector3(0, 0, 900.0);
  ASSERT_TRUE(r.session().offerSkill(r.session().last().skill.request, std::make_shared<const SkillPlan>(far)));
  r.run(0.01);
  r.press(kSkill);
  r.run(2.0, [](const TeleopOutput& out) { return out.skill.state == SkillState::Running; });
  EXPECT_EQ(r.session().last().skill.last_end, SkillEnd::Unreachable);
  EXPECT_EQ(r.session().last().skill.end_track, 1);
  const kinematics::Vector3 stopped = r.tip(1);
  r.run(0.2);
  EXPECT_LT((r.tip(1) - stopped).norm(), 1e-9) << "holds where it stopped; the master aligns first";
  r.run(1.5);
  // The emergency stop during a run: stopped at once, the skill ended, nothing moves afterwards.
  r.press(kSkill);
  ASSERT_TRUE(r.session().offerSkill(r.session().last().skill.request,
                                     std::make_shared<const SkillPlan>(circlePlan(r.session().last(), 5.0, 0.0))));
  r.run(0.01);
  r.press(kSkill);
  r.run(0.5);
  ASSERT_EQ(r.session().last().skill.state, SkillState::Running)
      << toString(r.session().last().skill.last_end) << " track " << r.session().last().skill.end_track << " at "
      << r.session().last().skill.time_s;
  r.pedals[kEstop] = true;
  r.run(0.002);
  EXPECT_EQ(r.session().phase(), SessionPhase::Stopped);
  EXPECT_EQ(r.session().last().skill.last_end, SkillEnd::EmergencyStop);
  const kinematics::Vector3 at_stop = r.tip(1);
  r.run(0.5);
  EXPECT_LT((r.tip(1) - at_stop).norm(), 1e-12);
}

TEST(SkillSession, WithoutASkillInTheProgramThePedalDoesNothing) {
  SkillRun r(Program::loadNamedWithPatch(
      "two-arms-manual", {{"pedals", {{"skill", "skill"}}}, {"skill", nullptr}, {"move_in_s", 0.3}}, "no skill"));
  r.operate();
  r.press(kSkill);
  EXPECT_EQ(r.session().last().skill.state, SkillState::None);
  EXPECT_EQ(r.session().last().skill.request, 0U);
  EXPECT_EQ(r.session().last().snap[0], SnapState::Engaged);
}

}  // namespace
