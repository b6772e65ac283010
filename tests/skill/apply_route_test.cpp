// Issue 9: the mechanisms that carry the acceptance run's joint-jump and shaft-contact scenes, each on the scene
// that needed it, checked by the test's own kinematics: the right robot's start posture on another elbow branch
// (scene 2, its wrist far from the singularity where the home branch's passes through it), a link move led round
// another instrument's shaft (scene 26, the right shaft sweeping through the camera's between 1.1 and 1.2), the
// sync partner held back along its jaw axis (scene 18, the right shaft clipping the left shaft's end during the
// winding) and linear moves led round the partner's shaft (scene 13, 1.4 / 2.3).
//
// Issue 17 (the learning's new event timing, 2026-12-20): with the skills now learnt, none of the 12 acceptance
// scenes that needed a route before is refused with the link detours or the sync hold-back switched off, so the
// three tests of those routes are disabled (run them with --gtest_also_run_disabled_tests: each scans the scenes,
// sceneNeeding) until scenes are built that need them; the elbow-branch test still runs. The sync hold-back is
// tested on a foreign demonstration that needs it (apply_sample_test.cpp, SkillApplySampleRoute).
#include <gtest/gtest.h>

#include "apply_support.hpp"
#include "test_support.hpp"

namespace aramis::skill::apply_test {
namespace {

class SkillApplyRoute : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(tempDir("route"));
    learned_ = new LearnedSkill(learnKnot(*dir_, 3));  // the acceptance run's knowledge
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete learned_;
    delete dir_;
  }
  // Scene i of the acceptance run (scenes 0..i drawn in order).
  static SceneSpec scene(int i) {
    test::Random rnd(2026);
    const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
    SceneSpec spec;
    for (int k = 0; k <= i; ++k) spec = acceptanceScene(*learned_, setup, rnd, k);
    return spec;
  }
  static SkillResult apply(const SceneSpec& spec, const InstantiationSettings& settings, const std::string& name) {
    const model::Scene s = model::Scene::load(writeScene(*dir_ / (name + ".json"), spec));
    return Instantiator(learned_->task, settings).apply(learned_->knowledge, s);
  }
  // Scene i instantiated with the task's settings: every criterion met.
  static SkillResult applied(int i) {
    const SceneSpec spec = scene(i);
    SkillResult r = apply(spec, learned_->settings, "scene" + std::to_string(i));
    EXPECT_TRUE(r.ok) << r.reason;
    if (r.ok) expectCorrect(r.recording, r.primitives, spec, learned_->knowledge, "scene " + std::to_string(i));
    return r;
  }
  // Scene i with a mechanism switched off (`off`): refused, the reason naming every one of `names`.
  static void expectRefusedWithout(int i, const InstantiationSettings& off, const std::vector<std::string>& names) {
    const SkillResult refused = apply(scene(i), off, "scene" + std::to_string(i) + "_off");
    ASSERT_FALSE(refused.ok);
    for (const std::string& name : names) EXPECT_NE(refused.reason.find(name), std::string::npos) << refused.reason;
  }
  // The first of the acceptance scenes that needed a mechanism in the runs of docs/skill.md ("Status") which,
  // with the mechanism switched off, is refused naming every one of `names`: which scene needs a route depends
  // on the learned skill (the events' timing moves the learned ends by a few millimetres), the mechanism does not.
  static int sceneNeeding(int preferred, const InstantiationSettings& off, const std::vector<std::string>& names) {
    std::vector<int> order{preferred};
    for (int i : {13, 18, 26, 7, 15, 19, 2, 20, 3, 11, 23, 27})
      if (i != preferred) order.push_back(i);
    for (int i : order) {
      const SkillResult refused = apply(scene(i), off, "scene" + std::to_string(i) + "_probe");
      const bool named = std::all_of(names.begin(), names.end(),
                                     [&](const std::string& n) { return refused.reason.find(n) != std::string::npos; });
      if (!refused.ok && named) return i;
    }
    ADD_FAILURE() << "no acceptance scene needs the mechanism (none refused naming " << names.front() << ")";
    return preferred;
  }
  static fs::path* dir_;
  static LearnedSkill* learned_;
};
fs::path* SkillApplyRoute::dir_ = nullptr;
LearnedSkill* SkillApplyRoute::learned_ = nullptr;

kinematics::Transform poseOf(const io::TrajectorySample& s) {
  kinematics::Transform p = kinematics::Transform::Identity();
  p.linear() = s.orientation.toRotationMatrix();
  p.translation() = s.position;
  return p;
}

// The largest joint step over the track's samples divided by what the joint's speed limit allows per sample,
// following nearest-solution IK from `start`; infinity where a sample is out of reach.
double worstStepRatio(const model::Track& track, const std::vector<io::TrajectorySample>& samples,
                      const kinematics::Joints& start) {
  const kinematics::ArmKinematics arm = track.kinematics();
  kinematics::ArmJoints current{start, {}};
  double worst = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const kinematics::ArmSolution sol = arm.solve(poseOf(samples[i]), current);
    if (!sol.ok) return std::numeric_limits<double>::infinity();
    if (i > 0) {
      const double dt = samples[i].t - samples[i - 1].t;
      for (int j = 0; j < kinematics::kRobotDof; ++j)
        worst = std::max(worst, std::abs(sol.joints.robot[j] - current.robot[j]) /
                                    (track.robot.chain.limits(j).max_speed_rad_s * dt));
    }
    current = sol.joints;
  }
  return worst;
}

// Scene 2: near the right robot's wrist singularity (J5 about -5 deg in the home branch, elbow down) 1.1 cannot be
// followed from any posture of that branch (a jump of the nearest solution, J4 at 70 times its limit); the
// instantiator starts the right robot on its other elbow branch, whose wrist stays far from the singularity.
// Checked with the test's own IK: every in-limit solution at the right's scene pose, followed sample by sample
// along the instantiated track; from each one of the home branch some joint steps more than max_slowdown times
// its speed limit, from one of another branch none exceeds its limit.
TEST_F(SkillApplyRoute, StartPostureOnAnotherElbowBranchKeepsTheWristOffItsSingularity) {
  const SceneSpec spec = scene(2);
  const SkillResult r = apply(spec, learned_->settings, "scene2");
  ASSERT_TRUE(r.ok) << r.reason;
  expectCorrect(r.recording, r.primitives, spec, learned_->knowledge, "scene 2");
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const model::Track& right = setup.track(1);
  const kinematics::ArmKinematics arm = right.kinematics();
  const kinematics::ArmSolution at_home = arm.solve(poseOf(r.recording.tracks.at(1).front()), {right.home, {}});
  ASSERT_TRUE(at_home.ok);
  kinematics::IkSolutions all;
  arm.robotIk().solveAll(arm.mounting().basisTRobot().inverse() * at_home.basis_T_flange, all);
  const kinematics::Branch home = arm.robotIk().classify(at_home.joints.robot);
  double best_home = std::numeric_limits<double>::infinity(), best_other = best_home;
  for (const kinematics::IkSolution& s : all) {
    const double ratio = worstStepRatio(right, r.recording.tracks.at(1), s.q);
    const bool home_branch = s.branch.shoulder_back == home.shoulder_back && s.branch.elbow_down == home.elbow_down;
    (home_branch ? best_home : best_other) = std::min(home_branch ? best_home : best_other, ratio);
  }
  EXPECT_GT(best_home, learned_->settings.max_slowdown) << "a posture of the home branch would have carried it";
  EXPECT_LE(best_other, 1.0) << "no posture of another branch follows the skill within the joint speed limits";
}

// A box: centre, axes (columns), half extents.
struct Box {
  Vec c;
  Eigen::Matrix3d r;
  Vec h;
};

// The largest gap between the boxes' projections over the 15 axes of the separating axis theorem: positive when
// the boxes are apart (a lower bound of their distance), negative or zero when they overlap.
double separatingGap(const Box& a, const Box& b) {
  std::vector<Vec> axes;
  for (int i = 0; i < 3; ++i) {
    axes.emplace_back(a.r.col(i));
    axes.emplace_back(b.r.col(i));
    for (int j = 0; j < 3; ++j) {
      const Vec x = a.r.col(i).cross(b.r.col(j));
      if (x.norm() > 1e-9) axes.push_back(x.normalized());
    }
  }
  double gap = -std::numeric_limits<double>::infinity();
  for (const Vec& l : axes) {
    double ra = 0.0, rb = 0.0;
    for (int i = 0; i < 3; ++i) {
      ra += a.h[i] * std::abs(a.r.col(i).dot(l));
      rb += b.h[i] * std::abs(b.r.col(i).dot(l));
    }
    gap = std::max(gap, std::abs((b.c - a.c).dot(l)) - ra - rb);
  }
  return gap;
}

// The shaft as the set-up's collision boxes describe it (docs/collision.md): a square prism of the shaft diameter
// along z of the instrument base frame I, from the flange to the wrist joint L; the frames from the trocar
// kinematics of the tip pose.
Box shaftBox(const kinematics::TrocarKinematics& trocar, const kinematics::Transform& basis_T_flange,
             const kinematics::InstrumentJoints& joints, double diameter) {
  const auto frames = trocar.instrumentFrames(basis_T_flange, joints);
  const Vec from = frames[0].translation(), to = frames[1].translation();
  return {0.5 * (from + to), frames[0].linear(), Vec(0.5 * diameter, 0.5 * diameter, 0.5 * (to - from).norm())};
}

// Scene 26: the learned end of 1.1 and the start of 1.2 both lie next to the camera's shaft (at its home), and
// the right shaft, moved straight between them, sweeps through it; the instantiator leads that link move round via
// a point off its middle. Checked with the test's own shaft boxes (trocar frames: instrument base to wrist joint,
// shaft diameter square) and its own separating-axis test: the instantiated right shaft's box stays apart from the
// camera's at every sample, while along the straight move between the same two poses they overlap; with detours
// switched off the scene is refused naming that pair.
TEST_F(SkillApplyRoute, DISABLED_LinkMoveIsLedRoundAnotherInstrumentsShaft) {
  InstantiationSettings off = learned_->settings;
  off.link_detour_mm = 0.0;
  const int i = sceneNeeding(26, off, {"right.shaft / camera.shaft"});
  const SkillResult r = applied(i);
  ASSERT_TRUE(r.ok);
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const model::Track& right = setup.track(1);
  const model::Track& camera = setup.track(4);
  const kinematics::ArmKinematics right_arm = right.kinematics(), camera_arm = camera.kinematics();
  const Box cam =
      shaftBox(camera_arm.trocar(), camera_arm.flangePose(camera.home), {}, camera.instrument.shaft_diameter_mm);
  const auto gap = [&](const kinematics::Transform& tip) {
    const kinematics::TrocarSolution s = right_arm.trocar().solve(tip);
    return separatingGap(shaftBox(right_arm.trocar(), s.basis_T_flange, s.joints, right.instrument.shaft_diameter_mm),
                         cam);
  };
  double closest = std::numeric_limits<double>::infinity();
  for (const io::TrajectorySample& s : r.recording.tracks.at(1)) closest = std::min(closest, gap(poseOf(s)));
  EXPECT_GT(closest, 0.0) << "the right shaft's box overlaps the camera shaft's";
  expectRefusedWithout(i, off, {"right.shaft / camera.shaft"});
}

// The smallest gap between the right and the left shaft boxes over the instantiated skill (test's own trocar
// frames and separating-axis test).
double closestShafts(const io::Recording& rec) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const model::Track& right = setup.track(1);
  const model::Track& left = setup.track(2);
  const kinematics::ArmKinematics ra = right.kinematics(), la = left.kinematics();
  const auto box = [](const kinematics::ArmKinematics& arm, const model::Track& t, const io::TrajectorySample& s) {
    const kinematics::TrocarSolution sol = arm.trocar().solve(poseOf(s));
    return shaftBox(arm.trocar(), sol.basis_T_flange, sol.joints, t.instrument.shaft_diameter_mm);
  };
  double closest = std::numeric_limits<double>::infinity();
  const auto& r = rec.tracks.at(1);
  const auto& l = rec.tracks.at(2);
  for (std::size_t i = 0; i < r.size() && i < l.size(); ++i)
    closest = std::min(closest, separatingGap(box(ra, right, r[i]), box(la, left, l[i])));
  return closest;
}

// Scene 18: during the winding (1.3) the right shaft crosses the left instrument's wrist about 5 mm beyond the end
// of the left shaft and clips that end; the instantiator holds the left (its sync tasklet 2.2 and what follows)
// back along its jaw axis, which leaves the winding around that axis as it was. Checked: every criterion (the
// winding number by the test's own code), the two shaft boxes apart at every sample by the test's own
// separating-axis test, and without the hold-back (sync_retract_mm 0) the scene refused naming the two shafts.
TEST_F(SkillApplyRoute, DISABLED_SyncPartnerHeldBackAlongItsJawAxisKeepsTheShaftsApart) {
  InstantiationSettings off = learned_->settings;
  off.sync_retract_mm = 0.0;
  const int i = sceneNeeding(18, off, {"tasklet 1.3 (2d)", "right.shaft / left.shaft"});
  const SkillResult r = applied(i);
  ASSERT_TRUE(r.ok);
  EXPECT_GT(closestShafts(r.recording), 0.0);
}

// Scene 13: while the left jaw goes to the thread end (2.3) its shaft sweeps into the right shaft, which rests over
// the left wrist in 1.4 (both learned linear moves); the instantiator leads the linear moves round via points off
// their middle (their learned ends kept). Checked: every criterion, the shaft boxes apart at every sample, and
// with neither detours nor the hold-back the scene refused naming the two shafts.
TEST_F(SkillApplyRoute, DISABLED_LinearMoveIsLedRoundThePartnersShaft) {
  InstantiationSettings off = learned_->settings;
  off.link_detour_mm = 0.0;
  off.sync_retract_mm = 0.0;
  const int i = sceneNeeding(13, off, {"right.shaft / left.shaft"});
  const SkillResult r = applied(i);
  ASSERT_TRUE(r.ok);
  EXPECT_GT(closestShafts(r.recording), 0.0);
}

}  // namespace
}  // namespace aramis::skill::apply_test
