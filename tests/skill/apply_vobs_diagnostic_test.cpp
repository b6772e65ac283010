// Issue 9 diagnostic (label slow, disabled: run it with --gtest_also_run_disabled_tests): in scenes 3, 19 and 27 of
// the 30-scene acceptance run the fluid of 1.2 found its way blocked although the learned path looked free. Here the
// virtual-obstacle map the instantiator builds for 1.2 and 1.3 (binary32 kernel, fluid::computeSamplesCpu) is
// compared, at the centre of every cell, with the double-precision collision model of the whole set-up
// (collision::SetUpCollisionModel, trocar and robot IK of kinematics::ArmKinematics) for the same tip pose: the right
// tip at the cell centre with its scene orientation, the other arms at their scene poses. Each cell's cause in the
// model is counted (unreachable and why, scene obstacle, the first colliding pair), so the output says what fills the
// map.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "apply_support.hpp"
#include "aramis/collision/collision_model.hpp"
#include "aramis/fluid/virtual_obstacles.hpp"
#include "test_support.hpp"

namespace aramis::skill::apply_test {
namespace {

// What the double-precision model says about the right tip at `p` with orientation `r`: "free" or the cause.
std::string modelCause(const model::Scene& scene, collision::SetUpCollisionModel& model,
                       const collision::TrackJoints& fixed, const kinematics::ArmJoints& seed, const Vec& p,
                       const Eigen::Matrix3d& r, const fluid::VobsBranch& branch) {
  for (const model::SceneObstacle& o : scene.obstacles)
    if (o.contains(p)) return "scene obstacle";
  kinematics::Transform pose = kinematics::Transform::Identity();
  pose.linear() = r;
  pose.translation() = p;
  const kinematics::ArmSolution sol = scene.setup.track(1).kinematics().solve(pose, seed);
  if (!sol.ok) return "unreachable: " + sol.message.substr(0, sol.message.find_first_of("(0123456789"));
  collision::TrackJoints tj = fixed;
  tj[0] = sol.joints;
  const collision::CollisionReport report = model.check(tj);
  if (report.pairs.empty()) {
    // Free with the nearest solution; which wrist branch is that, and has the kernel's branch one within limits?
    const kinematics::ArmKinematics arm = scene.setup.track(1).kinematics();
    kinematics::IkSolutions all;
    arm.robotIk().solveAll(arm.mounting().basisTRobot().inverse() * sol.basis_T_flange, all);
    bool kernel_branch = false;
    for (const kinematics::IkSolution& q : all)
      kernel_branch |= q.branch.shoulder_back == (branch.shoulder != 0) && q.branch.elbow_down == (branch.elbow != 0) &&
                       q.branch.wrist_flip == (branch.wrist_flip != 0);
    const kinematics::Branch used = arm.robotIk().classify(sol.joints.robot);
    return std::string("free (nearest solution ") + (used.wrist_flip ? "wrist flipped" : "wrist not flipped") +
           (kernel_branch ? "; the kernel's branch has an in-limit solution)"
                          : "; no in-limit solution in the kernel's branch)");
  }
  return model.partName(report.pairs.front().a) + " / " + model.partName(report.pairs.front().b);
}

TEST(SkillApplyDiagnostic, DISABLED_VirtualObstaclesOfFluidBlockedScenesAgreeWithTheCollisionModelAtEveryCellCentre) {
  const fs::path dir = tempDir("vobs_diag");
  const LearnedSkill learned = learnKnot(dir, 3);  // the acceptance run's knowledge
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const char* seed = std::getenv("ARAMIS_SEED");   // another draw than the acceptance run's
  const char* only = std::getenv("ARAMIS_SCENE");  // one scene instead of 3, 19, 27
  test::Random rnd(seed != nullptr ? static_cast<std::uint64_t>(std::stoull(seed)) : 2026U);
  std::map<int, SceneSpec> specs;
  for (int i = 0; i < 30; ++i) specs[i] = acceptanceScene(learned, setup, rnd, i);
  const std::vector<int> numbers = only != nullptr ? std::vector<int>{std::stoi(only)} : std::vector<int>{3, 19, 27};
  for (const int number : numbers) {
    const SceneSpec& spec = specs.at(number);
    const model::Scene scene = model::Scene::load(writeScene(dir / "scene.json", spec));
    const Eigen::Isometry3d frame = frameOf(spec.poses.at(1).translation(), spec.poses.at(2).translation());

    // Every arm at its scene pose, from the IK solution nearest home (the instantiator's first start posture).
    collision::SetUpCollisionModel model(scene.setup);
    collision::TrackJoints fixed = model.homeJoints();
    model::Scene problem_scene = scene;
    for (model::Track& t : problem_scene.setup.tracks) {
      if (!scene.tracks.count(t.id)) continue;
      const kinematics::ArmSolution s = t.kinematics().solve(scene.track(t.id).basis_T_tip, {t.home, {}});
      ASSERT_TRUE(s.ok) << "track " << t.id << ": " << s.message;
      fixed[static_cast<std::size_t>(t.id - 1)] = s.joints;
      t.home = s.joints.robot;
    }
    const kinematics::ArmJoints right_start = fixed[0];
    const Eigen::Matrix3d right_r = scene.track(1).basis_T_tip.linear();

    for (const char* id : {"1.2", "1.3"}) {
      const nlohmann::json& k = learned.knowledge.at("tasklets").at(id);
      const fluid::GridPlane plane = gridOf(k, frame, learned.settings);
      const std::vector<Vec> path = learnedPath(k, frame);
      // The instantiator puts the right tip where the primitive starts (orientation kept) for the kernel's branch.
      model::Scene s = problem_scene;
      s.tracks[1].basis_T_tip.translation() = plane.toBasis(plane.toGrid(path.front()));
      const int sub = learned.settings.sub;
      const fluid::VirtualObstacleProblem problem(s, 1, plane, sub);
      const fluid::SampleMap map = fluid::computeSamplesCpu(problem, 1);
      const int n = plane.cells(), side = problem.samples();
      ASSERT_EQ(map.size(), static_cast<std::size_t>(side * side));
      // The map of the other wrist branch: the set-up's home moved to the in-limit posture at the primitive's start
      // with the other sign of sin(theta5) (same shoulder and elbow, nearest home), which the kernel then takes.
      model::Scene s2 = s;
      bool has_other = false;
      for (model::Track& t : s2.setup.tracks) {
        if (t.id != 1) continue;
        const kinematics::ArmKinematics arm = t.kinematics();
        const kinematics::ArmSolution nearest = arm.solve(s.tracks[1].basis_T_tip, {t.home, {}});
        ASSERT_TRUE(nearest.ok) << nearest.message;
        const kinematics::Branch own = arm.robotIk().classify(nearest.joints.robot);
        kinematics::IkSolutions all;
        arm.robotIk().solveAll(arm.mounting().basisTRobot().inverse() * nearest.basis_T_flange, all);
        const kinematics::Joints home = t.home;
        double best = 1e300;
        for (const kinematics::IkSolution& q : all)
          if (q.branch.shoulder_back == own.shoulder_back && q.branch.elbow_down == own.elbow_down &&
              q.branch.wrist_flip != own.wrist_flip && (q.q - home).norm() < best) {
            best = (q.q - home).norm();
            t.home = q.q;
          }
        has_other = best < 1e300;
      }
      // Without a posture on the other wrist branch at the start, the one map stands for both.
      const fluid::VirtualObstacleProblem problem2(has_other ? s2 : s, 1, plane, sub);
      if (has_other) {
        ASSERT_NE(problem2.branch().wrist_flip, problem.branch().wrist_flip);
      }
      const fluid::SampleMap map2 = fluid::computeSamplesCpu(problem2, 1);
      int both_blocked = 0, both_kernel_only = 0, both_model_only = 0;
      int kernel_blocked = 0, model_blocked = 0, kernel_only = 0, model_only = 0, cells_any = 0;
      std::map<std::string, int> causes, causes_kernel_only;
      for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) {
          const int a = ix * sub + sub / 2, b = iy * sub + sub / 2;  // the sub-cell at the cell centre (odd sub)
          bool any = false;
          for (int dy = 0; dy < sub; ++dy)
            for (int dx = 0; dx < sub; ++dx)
              any |= map[static_cast<std::size_t>((iy * sub + dy) * side + ix * sub + dx)] != 0;
          cells_any += any ? 1 : 0;
          const bool kernel = map[static_cast<std::size_t>(b * side + a)] != 0;
          const std::string cause =
              modelCause(s, model, fixed, right_start, plane.toBasis({ix + 0.5, iy + 0.5}), right_r, problem.branch());
          const bool blocked = cause.rfind("free", 0) != 0;
          const bool both = kernel && map2[static_cast<std::size_t>(b * side + a)] != 0;
          both_blocked += both ? 1 : 0;
          both_kernel_only += both && !blocked ? 1 : 0;
          both_model_only += !both && blocked ? 1 : 0;
          kernel_blocked += kernel ? 1 : 0;
          model_blocked += blocked ? 1 : 0;
          if (blocked) ++causes[cause];
          if (kernel && !blocked) {
            ++kernel_only;
            ++causes_kernel_only[cause];
          }
          if (!kernel && blocked) {
            ++model_only;
            ++causes_kernel_only["(model only) " + cause];
          }
        }
      std::cout << "scene " << number << ", " << id << ": kernel branch shoulder " << problem.branch().shoulder
                << " elbow " << problem.branch().elbow << " wrist_flip " << problem.branch().wrist_flip << "; " << n
                << " x " << n << " cells of " << plane.cellSize() << " mm; at the cell centres the kernel blocks "
                << kernel_blocked << ", the double model " << model_blocked << "; kernel only " << kernel_only
                << ", model only " << model_only << "; cells with any blocked sub-cell " << cells_any << "\n";
      for (const auto& [cause, count] : causes) std::cout << "  model: " << cause << ": " << count << "\n";
      for (const auto& [cause, count] : causes_kernel_only)
        std::cout << "  disagree: " << cause << ": " << count << "\n";
      std::cout << "  both wrist branches" << (has_other ? "" : " (none other at the start)")
                << " (an obstacle where both maps have one): " << both_blocked << " blocked; kernel only "
                << both_kernel_only << ", model only " << both_model_only << "\n";
      if (only == nullptr) {  // the three scenes have an obstacle on 1.2 and 1.3
        EXPECT_GT(kernel_blocked, 0) << id;
      }
      // binary32 against double: a cell centre on the boundary of a colliding region may fall either way
      const int boundary = n * n / 200;
      EXPECT_LE(both_kernel_only, boundary) << id << ": both kernel maps block cells the double model finds free";
      EXPECT_LE(both_model_only, boundary) << id << ": the kernel maps free cells the double model finds blocked";
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace aramis::skill::apply_test
