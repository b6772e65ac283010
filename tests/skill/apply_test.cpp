// skill::Instantiator on knot skills learnt from synthesized demonstrations: the demonstration's own scene and a
// few moved ones (the 30-scene acceptance run is apply_acceptance_test.cpp, label slow), the relations of the
// task in the schedule, refusals, the settings of the task file and the preview encoder.
#include <gtest/gtest.h>

#include "apply_support.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/skill/skill_preview.hpp"
#include "test_support.hpp"

namespace aramis::skill::apply_test {
namespace {

class SkillApply : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(tempDir("lib"));
    learned_ = new LearnedSkill(learnKnot(*dir_, 2));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete learned_;
    delete dir_;
  }
  static SkillResult run(const SceneSpec& spec, const std::string& name) {
    const model::Scene scene = model::Scene::load(writeScene(*dir_ / (name + ".json"), spec));
    return Instantiator(learned_->task, learned_->settings).apply(learned_->knowledge, scene);
  }
  static SceneSpec base() { return demoScene(learned_->first_demo); }
  static const nlohmann::json& knowledge(const std::string& id) { return learned_->knowledge.at("tasklets").at(id); }
  static fs::path* dir_;
  static LearnedSkill* learned_;
};
fs::path* SkillApply::dir_ = nullptr;
LearnedSkill* SkillApply::learned_ = nullptr;

TEST_F(SkillApply, KnowledgeHoldsEveryLearnedTasklet) {
  EXPECT_EQ(learned_->knowledge.at("demonstrations"), 2);
  for (const char* id : {"1.1", "1.2", "1.3", "1.4", "1.5", "1.6", "2.1", "2.2", "2.3", "2.4"})
    EXPECT_TRUE(learned_->knowledge.at("tasklets").contains(id)) << id;
}

TEST_F(SkillApply, DemonstrationSceneMeetsEveryCriterion) {
  const SceneSpec spec = base();
  const SkillResult r = run(spec, "demo");
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.primitives.size(), 13U);
  expectCorrect(r.recording, r.primitives, spec, learned_->knowledge, "demonstration scene");
}

// Four moved scenes (seed 91, not the acceptance run's), the second with a sphere on 1.2, the fourth on 1.3: every
// criterion (the full 30-scene run is apply_acceptance_test.cpp, label slow).
TEST_F(SkillApply, MovedScenesWithAndWithoutAnObstacleMeetEveryCriterion) {
  test::Random rnd(91);
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  for (int i = 0; i < 4; ++i) {
    SceneSpec spec = moved(base(), rnd.unitVector(), rnd.uniform(0.0, 20.0) * M_PI / 180.0, setup.situs_center_mm,
                           rnd.unitVector() * rnd.uniform(0.0, 25.0));
    if (i % 2 == 1) {
      const Eigen::Isometry3d frame = frameOf(spec.poses.at(1).translation(), spec.poses.at(2).translation());
      const std::vector<Vec> path = learnedPath(knowledge(i == 1 ? "1.2" : "1.3"), frame);
      const Vec c = path[path.size() * 2 / 5];
      spec.obstacles.push_back({{"type", "sphere"}, {"center", {c.x(), c.y(), c.z()}}, {"radius", 2.0}});
    }
    const SkillResult r = run(spec, "moved" + std::to_string(i));
    ASSERT_TRUE(r.ok) << "scene " << i << ": " << r.reason;
    expectCorrect(r.recording, r.primitives, spec, learned_->knowledge, "scene " + std::to_string(i));
  }
}

// The scene gives tip poses, not joints. In this moved scene (the first of the 30-scene acceptance run) the right
// robot's posture nearest home runs into its J4 limit during 1.1 (its wrist is near the singularity, J5 about
// -12 deg), where IK continuity can only go on by flipping the wrist; the instantiator starts from the flipped
// posture instead. Checked here by following the instantiated right track with nearest-solution IK from the
// posture nearest home: somewhere a joint jumps by more than 90 degrees, so the skill that passes every criterion
// cannot have started there.
TEST(SkillApplyPosture, MovedSceneStartsFromTheWristPostureThatStaysWithinTheJointLimits) {
  const fs::path dir = tempDir("posture");
  const LearnedSkill learned = learnKnot(dir, 3);  // the acceptance run's knowledge
  test::Random rnd(2026);
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  // The acceptance run's expression, so that the draws come in the same order.
  const SceneSpec spec = moved(demoScene(learned.first_demo), rnd.unitVector(), rnd.uniform(0.0, 20.0) * M_PI / 180.0,
                               setup.situs_center_mm, rnd.unitVector() * rnd.uniform(0.0, 25.0));
  const model::Scene scene = model::Scene::load(writeScene(dir / "posture.json", spec));
  const SkillResult r = Instantiator(learned.task, learned.settings).apply(learned.knowledge, scene);
  fs::remove_all(dir);
  ASSERT_TRUE(r.ok) << r.reason;
  expectCorrect(r.recording, r.primitives, spec, learned.knowledge, "moved scene");
  const kinematics::ArmKinematics arm = setup.track(1).kinematics();
  kinematics::ArmJoints current{setup.track(1).home, {}};
  double worst_step = 0.0;
  bool first = true;
  for (const io::TrajectorySample& s : r.recording.tracks.at(1)) {
    kinematics::Transform pose = kinematics::Transform::Identity();
    pose.linear() = s.orientation.toRotationMatrix();
    pose.translation() = s.position;
    const kinematics::ArmSolution sol = arm.solve(pose, current);
    if (!sol.ok) break;  // out of reach from this posture: no continuous motion either
    if (!first) worst_step = std::max(worst_step, (sol.joints.robot - current.robot).cwiseAbs().maxCoeff());
    first = false;
    current = sol.joints;
  }
  EXPECT_GT(kinematics::rad2deg(worst_step), 90.0) << "the posture nearest home would have carried the skill";
}

TEST_F(SkillApply, TracksWaitForTheEventsTheirRelationsName) {
  const SkillResult r = run(base(), "relations");
  ASSERT_TRUE(r.ok) << r.reason;
  const auto s = [&](int t, int i) { return spanOf(r.primitives, t, i); };
  constexpr double eps = 1e-9;
  EXPECT_LE(s(2, 1).t1, s(1, 2).t0 + eps);   // 2.1 < 1.2
  EXPECT_NEAR(s(1, 3).t0, s(2, 2).t0, eps);  // 1.3 = 2.2
  EXPECT_NEAR(s(1, 3).t1, s(2, 2).t1, eps);
  EXPECT_NEAR(s(1, 4).t0, s(2, 3).t0, eps);  // 1.4 = 2.3
  EXPECT_NEAR(s(1, 4).t1, s(2, 3).t1, eps);
  EXPECT_LE(s(3, 1).t1, s(2, 3).t0 + eps);   // 3.1 < 2.3
  EXPECT_LE(s(3, 2).t1, s(2, 3).t0 + eps);   // 3.2 < 2.3
  EXPECT_LE(s(2, 3).t1, s(3, 3).t0 + eps);   // 2.3 < 3.3
  EXPECT_NEAR(s(1, 5).t0, s(2, 4).t0, eps);  // 1.5 = 2.4
  for (int track = 1; track <= 3; ++track)
    for (int i = 2; i <= 6; ++i) {
      bool has = false;
      for (const auto& p : r.primitives) has |= p.id.track == track && p.id.index == i;
      if (has) {
        EXPECT_LE(s(track, i - 1).t1, s(track, i).t0 + eps) << track << "." << i;
      }
    }
  // The assistant waits holding its pose between delivering (3.2) and releasing (3.3).
  const auto& a = r.recording.tracks.at(3);
  const Vec held = a[indexAt(a, s(3, 2).t1) + 1].position;
  for (const auto& sample : a)
    if (sample.t > s(3, 2).t1 + 0.01 && sample.t < s(3, 3).t0) {
      ASSERT_LT((sample.position - held).norm(), 1e-9);
    }
  // The released assistant is open at the end; the 2d primitives of track 1 took the fluid path.
  EXPECT_LT(a.back().grip, 0.5);
  EXPECT_EQ(r.fluids.size(), 2U);
}

// Robot joint speeds of one track's samples (rad/s, per joint, between sample i-1 and i), by nearest-solution IK
// from the posture nearest home: written here again rather than taken from the instantiator's check.
std::vector<kinematics::Joints> jointSpeeds(const model::Track& track,
                                            const std::vector<io::TrajectorySample>& samples) {
  const kinematics::ArmKinematics arm = track.kinematics();
  kinematics::ArmJoints current{track.home, {}};
  std::vector<kinematics::Joints> out;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    kinematics::Transform pose = kinematics::Transform::Identity();
    pose.linear() = samples[i].orientation.toRotationMatrix();
    pose.translation() = samples[i].position;
    const kinematics::ArmSolution sol = arm.solve(pose, current);
    EXPECT_TRUE(sol.ok) << "sample " << i << ": " << sol.message;
    if (!sol.ok) return out;
    if (i > 0) out.push_back((sol.joints.robot - current.robot).cwiseAbs() / (samples[i].t - samples[i - 1].t));
    current = sol.joints;
  }
  return out;
}

// A joint of the right robot given a speed limit 0.6 times the fastest it moves in the demonstration scene: the
// primitive where it moved fastest is not refused but instantiated slower (thesis 5.7.6: the other tracks' waits
// follow), and every sample stays under the new limit.
TEST_F(SkillApply, APrimitiveTooFastForAJointIsSlowedDownUnderTheLimit) {
  const SceneSpec spec = base();
  const SkillResult fast = run(spec, "speed_fast");
  ASSERT_TRUE(fast.ok) << fast.reason;
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const std::vector<kinematics::Joints> v0 = jointSpeeds(setup.track(1), fast.recording.tracks.at(1));
  ASSERT_FALSE(v0.empty());
  // The joint nearest its limit, its fastest sample interval and the primitive that holds it.
  int joint = 0;
  std::size_t worst = 0;
  double worst_ratio = 0.0;
  for (std::size_t i = 0; i < v0.size(); ++i)
    for (int j = 0; j < kinematics::kRobotDof; ++j) {
      const double ratio = v0[i][j] / setup.track(1).robot.chain.limits(j).max_speed_rad_s;
      if (ratio > worst_ratio) {
        worst_ratio = ratio;
        joint = j;
        worst = i;
      }
    }
  const double t_worst = fast.recording.tracks.at(1)[worst + 1].t;
  const InstantiatedPrimitive* slowed = nullptr;
  for (const InstantiatedPrimitive& p : fast.primitives)
    if (p.id.track == 1 && t_worst > p.t0 && t_worst <= p.t1) slowed = &p;
  ASSERT_NE(slowed, nullptr) << "the fastest joint motion lies in a tasklet, not a link move";
  const double limit = 0.6 * v0[worst][joint];

  // The same robot with that joint's limit lowered, as a robot file the scene names for track 1.
  nlohmann::json robot = nlohmann::json::parse(std::ifstream(aramis::model::resolveModel("robots", "melfa6sl")));
  robot["joints"][static_cast<std::size_t>(joint)]["max_speed"] = kinematics::rad2deg(limit);
  const fs::path robot_file = *dir_ / "slow_robot.json";
  std::ofstream(robot_file) << robot.dump(2);
  const fs::path scene_file = writeScene(*dir_ / "speed_slow.json", spec);
  nlohmann::json scene_doc = nlohmann::json::parse(std::ifstream(scene_file));
  scene_doc["robots"]["1"] = {{"robot", robot_file.string()}};
  std::ofstream(scene_file) << scene_doc.dump(2);
  const model::Scene scene = model::Scene::load(scene_file);
  ASSERT_NEAR(scene.setup.track(1).robot.chain.limits(joint).max_speed_rad_s, limit, 1e-9);
  const SkillResult slow = Instantiator(learned_->task, learned_->settings).apply(learned_->knowledge, scene);
  ASSERT_TRUE(slow.ok) << slow.reason;

  const std::vector<kinematics::Joints> v1 = jointSpeeds(scene.setup.track(1), slow.recording.tracks.at(1));
  ASSERT_EQ(v1.size() + 1, slow.recording.tracks.at(1).size());
  for (std::size_t i = 0; i < v1.size(); ++i)
    for (int j = 0; j < kinematics::kRobotDof; ++j)
      ASSERT_LE(v1[i][j], scene.setup.track(1).robot.chain.limits(j).max_speed_rad_s * (1.0 + 1e-9))
          << "joint " << j + 1 << " at t=" << slow.recording.tracks.at(1)[i + 1].t;
  // The primitive took at least the factor the speed had to come down by (1 / 0.6, less 5 % for the sampling).
  const Span before = spanOf(fast.primitives, slowed->id.track, slowed->id.index);
  const Span after = spanOf(slow.primitives, slowed->id.track, slowed->id.index);
  EXPECT_GE(after.t1 - after.t0, 0.95 / 0.6 * (before.t1 - before.t0)) << slowed->id.str();
  EXPECT_GT(slow.duration, fast.duration);
  // The relations still hold in the new timing.
  constexpr double eps = 1e-9;
  for (const Relation& rel : learned_->task.relations) {
    const Span a = spanOf(slow.primitives, rel.a.track, rel.a.index);
    const Span b = spanOf(slow.primitives, rel.b.track, rel.b.index);
    if (rel.kind == RelationKind::kBefore) {
      EXPECT_LE(a.t1, b.t0 + eps) << rel.a.str() << " < " << rel.b.str();
    }
    if (rel.kind == RelationKind::kSame) {
      EXPECT_NEAR(a.t0, b.t0, eps) << rel.a.str() << " = " << rel.b.str();
      EXPECT_NEAR(a.t1, b.t1, eps) << rel.a.str() << " = " << rel.b.str();
    }
  }
  expectCorrect(slow.recording, slow.primitives, spec, learned_->knowledge, "slowed demonstration scene");
}

TEST_F(SkillApply, RefusesAnObstacleOnTheGoalNamingTheTasklet) {
  SceneSpec spec = base();
  const Eigen::Isometry3d frame = frameOf(spec.poses.at(1).translation(), spec.poses.at(2).translation());
  const Vec goal = learnedPath(knowledge("1.3"), frame).back();
  spec.obstacles.push_back({{"type", "box"},
                            {"center", {goal.x(), goal.y(), goal.z()}},
                            {"half", {4.0, 4.0, 4.0}},
                            {"q", {1.0, 0.0, 0.0, 0.0}}});
  const SkillResult r = run(spec, "goal");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("1.3"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("obstacle"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.recording.empty());
}

TEST_F(SkillApply, RefusesAnUnreachableScene) {
  const SceneSpec spec = moved(base(), Vec::UnitY(), 0.0, Vec::Zero(), Vec(0, 0, 400));
  const SkillResult r = run(spec, "far");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("reach"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("track"), std::string::npos) << r.reason;
}

TEST_F(SkillApply, ResultJsonFollowsFormats34) {
  const SkillResult r = run(base(), "json");
  ASSERT_TRUE(r.ok) << r.reason;
  const nlohmann::ordered_json j = resultJson(r);
  EXPECT_EQ(j.begin().key(), "ok");
  EXPECT_EQ(j.at("ok"), true);
  EXPECT_GT(j.at("duration").get<double>(), 5.0);
  ASSERT_EQ(j.at("primitives").size(), 13U);
  const auto& p = j.at("primitives")[0];
  std::vector<std::string> keys;
  for (const auto& [k, v] : p.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"track", "index", "type", "t0", "t1"}));
  EXPECT_TRUE(j.at("timing_ms").contains("total"));
  EXPECT_TRUE(j.at("timing_ms").contains("fluid"));
  EXPECT_TRUE(j.at("timing_ms").contains("vobs"));
  double last = 0;
  for (const auto& [id, s] : r.recording.tracks) last = std::max(last, s.back().t);
  EXPECT_NEAR(j.at("duration").get<double>(), last, 1e-12);
}

TEST(SkillApplySettings, TaskFileKeysAreCheckedAndNamed) {
  const Task task = loadTaskNamed("knot-tying");
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(task.source));
  const InstantiationSettings s = parseInstantiationSettings(doc, "knot.json");
  EXPECT_TRUE(s.instrument_contacts);
  EXPECT_EQ(s.cells, 50);
  EXPECT_GE(s.max_slowdown, 1.0);
  ASSERT_TRUE(s.programmed.count("3.2"));
  EXPECT_EQ(s.programmed.at("3.2").target_end, (TaskletRef{2, 3}));
  auto expectError = [&](nlohmann::json d, const std::string& part) {
    try {
      parseInstantiationSettings(d, "knot.json");
      ADD_FAILURE() << "accepted, expected " << part;
    } catch (const model::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  nlohmann::json bad = doc;
  bad["apply"]["wobble"] = 1;
  expectError(bad, "knot.json.apply: unknown key 'wobble'");
  bad = doc;
  bad["apply"]["cells"] = 3;
  expectError(bad, "knot.json.apply.cells");
  bad = doc;
  bad["apply"]["max_slowdown"] = 0.5;
  expectError(bad, "knot.json.apply.max_slowdown");
  bad = doc;
  bad["apply"]["slowdown_margin"] = -0.1;
  expectError(bad, "knot.json.apply.slowdown_margin");
  bad = doc;
  bad["apply"]["detour_clearances_cells"] = {1.0, 9.0};
  expectError(bad, "knot.json.apply.detour_clearances_cells[1]");
  bad["apply"]["detour_clearances_cells"] = nlohmann::json::array();
  expectError(bad, "knot.json.apply.detour_clearances_cells");
  doc["apply"]["detour_clearances_cells"] = {2.0};
  EXPECT_EQ(parseInstantiationSettings(doc, "knot.json").detour_clearances_cells, std::vector<double>{2.0});
  bad = doc;
  for (const char* key : {"link_detour_mm", "link_detour_clearance_mm", "sync_retract_mm"}) {
    bad = doc;
    bad["apply"][key] = -1.0;
    expectError(bad, std::string("knot.json.apply.") + key);
    bad["apply"][key] = 0.0;  // 0 switches the mechanism off
    EXPECT_EQ(parseInstantiationSettings(bad, "knot.json").link_detour_mm,
              std::string(key) == "link_detour_mm" ? 0.0 : 16.0);
  }
  bad = doc;
  bad["tracks"][2]["tasklets"][1]["apply"]["target_end_of"] = "9.9";
  expectError(bad, "unknown tasklet 9.9");
}

TEST(SkillPreview, PngIsWellFormed) {
  RgbImage img{3, 2, std::vector<std::uint8_t>(18, 7)};
  const std::vector<std::uint8_t> png = encodePng(img);
  const std::vector<std::uint8_t> sig = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  ASSERT_GT(png.size(), 8U + 25U + 12U);
  EXPECT_TRUE(std::equal(sig.begin(), sig.end(), png.begin()));
  EXPECT_EQ(png[19], 3);  // IHDR width (big-endian, last byte)
  EXPECT_EQ(png[23], 2);  // height
  // IEND with its fixed CRC (the PNG specification's value for an empty IEND chunk).
  const std::vector<std::uint8_t> iend = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  EXPECT_TRUE(std::equal(iend.begin(), iend.end(), png.end() - 12));
}

}  // namespace
}  // namespace aramis::skill::apply_test
