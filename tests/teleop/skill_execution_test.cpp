// The skill's executor (teleop::SkillExecution, docs/teleop.md "The knot on a foot switch"): over random plans it
// plays the plan's samples at any session rate; a pull opens the gripper when the measured force reaches the
// learned one (a thread modelled by the test as a spring that tightens along the pull), holds there and fades the
// offset out without a jump; where the force never comes, the plan opens at its latest moment.
#include <gtest/gtest.h>

#include <cmath>

#include "aramis/teleop/skill_execution.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::teleop;

namespace {

using Forces = std::array<std::optional<kinematics::Vector3>, SkillExecution::kMaxTracks>;

kinematics::Transform pose(const kinematics::Vector3& p, const kinematics::Quaternion& q) {
  kinematics::Transform t = kinematics::Transform::Identity();
  t.linear() = q.toRotationMatrix();
  t.translation() = p;
  return t;
}

// A random smooth path per track: a few sinusoids in position and a slow turn, grips switching now and then.
SkillPlan randomPlan(test::Random& rnd, std::size_t samples, double cycle) {
  SkillPlan plan;
  plan.task = "random";
  plan.cycle_s = cycle;
  for (int id = 1; id <= 3; ++id) {
    SkillTrackPlan t;
    t.track = id;
    const kinematics::Vector3 c = rnd.unitVector() * 100.0, a = rnd.unitVector() * rnd.uniform(2.0, 20.0);
    const kinematics::Vector3 axis = rnd.unitVector();
    const double w = rnd.uniform(0.5, 3.0);
    for (std::size_t i = 0; i < samples; ++i) {
      const double s = static_cast<double>(i) * cycle;
      t.tip.push_back(pose(c + a * std::sin(w * s), kinematics::Quaternion(Eigen::AngleAxisd(0.3 * s, axis))));
      t.grip.push_back(std::fmod(s * w, 2.0) < 1.0 ? 1.0 : 0.0);
    }
    plan.tracks.push_back(std::move(t));
  }
  return plan;
}

// Track 1 pulls from p0 along `dir` over `pull_mm` (1.25 x the learned length: the elongation), opens at the far
// end, returns to the learned end and rests; the learned force is `force_n`.
struct Pull {
  kinematics::Vector3 p0 = kinematics::Vector3::Zero(), dir = kinematics::Vector3::UnitX();
  double learned_mm = 8.0, force_n = 2.0;
  std::size_t rest = 40, out = 300, back = 60, after = 200;
};

SkillPlan pullPlan(const Pull& p, double cycle) {
  SkillPlan plan;
  plan.task = "pull";
  plan.cycle_s = cycle;
  SkillTrackPlan t;
  t.track = 1;
  const kinematics::Quaternion q(Eigen::AngleAxisd(0.4, kinematics::Vector3::UnitY()));
  const auto add = [&](const kinematics::Vector3& x, double grip) {
    t.tip.push_back(pose(x, q));
    t.grip.push_back(grip);
  };
  for (std::size_t i = 0; i < p.rest; ++i) add(p.p0, 1.0);
  SkillRelease r;
  r.tasklet = "1.5";
  r.begin = t.tip.size();
  const double far = 1.25 * p.learned_mm;
  for (std::size_t i = 1; i <= p.out; ++i)
    add(p.p0 + p.dir * far * static_cast<double>(i) / static_cast<double>(p.out), 1.0);
  r.open = t.tip.size();
  for (std::size_t i = 1; i <= p.back; ++i)
    add(p.p0 + p.dir * (far - 0.25 * p.learned_mm * static_cast<double>(i) / static_cast<double>(p.back)), 0.0);
  r.end = t.tip.size() - 1;
  r.force_n = p.force_n;
  for (std::size_t i = 1; i <= p.after; ++i)
    add(p.p0 + p.dir * p.learned_mm + kinematics::Vector3(0, 0, 0.05 * static_cast<double>(i)), 0.0);
  t.releases.push_back(r);
  plan.tracks.push_back(std::move(t));
  return plan;
}

TEST(SkillExecution, PlaysEveryTrackOfRandomPlansAtTheSessionRate) {
  test::Random rnd(8);
  for (int k = 0; k < 20; ++k) {
    const double cycle = rnd.uniform(0.002, 0.01);
    const auto plan = std::make_shared<const SkillPlan>(randomPlan(rnd, 200 + static_cast<std::size_t>(k) * 7, cycle));
    SkillExecution run(plan);
    const double dt = 0.001;
    double t = 0.0, progress = 0.0;
    while (!run.done()) {
      run.step(dt, Forces{});
      t += dt;
      ASSERT_NEAR(run.time(), t, 1e-9);
      ASSERT_GE(run.progress(), progress);
      progress = run.progress();
      const double u = std::min(t / cycle, static_cast<double>(plan->samples() - 1));
      const auto i = static_cast<std::size_t>(std::floor(u));
      const std::size_t j = std::min(i + 1, plan->samples() - 1);
      for (const SkillTrackPlan& tp : plan->tracks) {
        const kinematics::Vector3 want =
            tp.tip[i].translation() +
            (u - static_cast<double>(i)) * (tp.tip[j].translation() - tp.tip[i].translation());
        ASSERT_LT((run.tip(tp.track).translation() - want).norm(), 1e-9) << "plan " << k << " t " << t;
        const double angle_ij =
            kinematics::Quaternion(tp.tip[i].linear()).angularDistance(kinematics::Quaternion(tp.tip[j].linear()));
        const double angle = kinematics::Quaternion(run.tip(tp.track).linear())
                                 .angularDistance(kinematics::Quaternion(tp.tip[i].linear()));
        ASSERT_LE(angle, angle_ij + 1e-9);
        ASSERT_EQ(run.grip(tp.track), tp.grip[i]);
      }
      ASSERT_LT(t, plan->duration() + 0.01) << "it ends with the plan";
    }
    EXPECT_GE(t, plan->duration() - 1e-9);
    EXPECT_DOUBLE_EQ(run.progress(), 1.0);
  }
}

// The spring: the thread is slack for `slack_mm` along the pull, then tightens by `n_per_mm`.
struct Thread {
  kinematics::Vector3 p0, dir;
  double slack_mm, n_per_mm;
  kinematics::Vector3 force(const kinematics::Vector3& tip) const {
    const double d = (tip - p0).dot(dir) - slack_mm;
    return d > 0.0 ? kinematics::Vector3(-dir * d * n_per_mm) : kinematics::Vector3::Zero();
  }
};

TEST(SkillExecution, APullOpensWhenTheMeasuredForceReachesTheLearnedOneThenHoldsAndBlendsBack) {
  test::Random rnd(21);
  for (int k = 0; k < 40; ++k) {
    Pull p;
    p.p0 = rnd.unitVector() * 50.0;
    p.dir = rnd.unitVector();
    p.learned_mm = rnd.uniform(4.0, 12.0);
    p.force_n = rnd.uniform(1.0, 3.0);
    const double cycle = rnd.uniform(0.002, 0.008);
    const auto plan = std::make_shared<const SkillPlan>(pullPlan(p, cycle));
    SkillExecutionParams params;
    params.release_fraction = rnd.uniform(0.7, 1.2);
    SkillExecution run(plan, params);
    // The force reaches the threshold somewhere between 20 % and 110 % of the learned pull.
    const double reach_mm = rnd.uniform(0.2, 1.1) * p.learned_mm;
    const Thread thread{p.p0, p.dir, reach_mm - 1.0, params.release_fraction * p.force_n};
    const double dt = 0.001;
    bool opened = false;
    kinematics::Vector3 held = kinematics::Vector3::Zero(), last = run.tip(1).translation();
    double opened_at = -1.0;
    const double plan_speed = std::max(1.25 * p.learned_mm / static_cast<double>(p.out), 0.05) / cycle;
    const double step_bound = (plan_speed + 1.875 * params.blend_speed_mm_s + 1.0) * dt;
    while (!run.done()) {
      Forces f{};
      f[0] = thread.force(run.tip(1).translation());
      const bool over = f[0]->norm() >= params.release_fraction * p.force_n;
      run.step(dt, f);
      const kinematics::Vector3 now = run.tip(1).translation();
      ASSERT_LT((now - last).norm(), step_bound) << "no jump, case " << k << " t " << run.time();
      last = now;
      if (!opened && over) {
        opened = true;
        opened_at = run.time();
        held = now;
        ASSERT_EQ(run.grip(1), 0.0) << "opens in the cycle the force is reached, case " << k;
      }
      if (!opened) {
        ASSERT_EQ(run.grip(1), 1.0) << "closed before the force, case " << k;
      }
      const auto sample = static_cast<std::size_t>(run.time() / cycle);
      if (opened && sample < plan->tracks[0].releases[0].end) {
        ASSERT_LT((now - held).norm(), 1e-9) << "holds where it opened";
        ASSERT_EQ(run.grip(1), 0.0);
      }
    }
    ASSERT_TRUE(opened) << "the thread tightens before the far end in every case " << k;
    const ReleaseOutcome& o = run.releases().at(0);
    EXPECT_TRUE(o.done && o.by_force) << k;
    EXPECT_NEAR(o.at_s, opened_at, 1e-9);
    EXPECT_GE(o.force_n, params.release_fraction * p.force_n);
    EXPECT_LT(o.at_s, static_cast<double>(plan->tracks[0].releases[0].open) * cycle) << "before the planned opening";
    EXPECT_LT((run.tip(1).translation() - plan->tracks[0].tip.back().translation()).norm(), 1e-9)
        << "the offset has faded out by the end";
  }
}

TEST(SkillExecution, WithoutTheForceThePlanOpensAtItsLatestMoment) {
  Pull p;
  const auto plan = std::make_shared<const SkillPlan>(pullPlan(p, 0.005));
  for (const bool measured : {false, true}) {
    SkillExecution run(plan);
    const SkillRelease& r = plan->tracks[0].releases[0];
    while (!run.done()) {
      Forces f{};
      if (measured) f[0] = kinematics::Vector3(0.1, 0.0, 0.0);  // far below the learned 2 N
      run.step(0.001, f);
      const auto sample = static_cast<std::size_t>(std::floor(run.time() / plan->cycle_s));
      if (sample < plan->samples()) {
        ASSERT_EQ(run.grip(1), plan->tracks[0].grip[sample]) << run.time();
      }
    }
    const ReleaseOutcome& o = run.releases().at(0);
    EXPECT_TRUE(o.done);
    EXPECT_FALSE(o.by_force);
    EXPECT_NEAR(o.at_s, static_cast<double>(r.open) * plan->cycle_s, 1e-12);
  }
}

TEST(SkillExecution, MalformedPlansAreRefusedNamingTheTrack) {
  const auto refuses = [](const SkillPlan& plan, const std::string& what) {
    try {
      SkillExecution run(std::make_shared<const SkillPlan>(plan));
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  test::Random rnd(3);
  const SkillPlan good = randomPlan(rnd, 50, 0.005);
  SkillPlan p = good;
  p.tracks.clear();
  refuses(p, "no tracks");
  p = good;
  p.cycle_s = 0.0;
  refuses(p, "cycle");
  p = good;
  p.tracks[1].grip.pop_back();
  refuses(p, "track 2: 50 poses but 49 grips");
  p = good;
  p.tracks[2].tip.pop_back();
  p.tracks[2].grip.pop_back();
  refuses(p, "track 3: the tracks differ");
  p = good;
  p.tracks[0].releases.push_back({10, 60, 70, 1.0, "1.5"});
  refuses(p, "track 1: release 1.5 lies outside");
  p = good;
  p.tracks[0].track = 7;
  refuses(p, "track 7 is not a track id");
  EXPECT_THROW(SkillExecution(nullptr), std::invalid_argument);
}

}  // namespace
