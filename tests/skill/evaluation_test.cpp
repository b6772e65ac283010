// Placements of a learned skill in the set-up and the evaluation's criteria (placement.hpp, evaluation.hpp;
// docs/skill.md "Placements" and "Evaluation"): the placed scenes checked with the tests' own geometry, the
// product's criteria checked against the tests' own checks (apply_support.hpp expectCorrect) and against
// results damaged one property at a time, and the CLI verbs `skill place` and `skill evaluate`.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

#include "apply_support.hpp"
#include "aramis/skill/evaluation.hpp"
#include "aramis/skill/events.hpp"
#include "aramis/skill/placement.hpp"
#include "cli_runner.hpp"

namespace aramis::skill::apply_test {
namespace {

using test::runCli;

struct Learned {
  Task task;
  nlohmann::json knowledge;
  io::Recording demo;
};

// synth-demo's defaults, learnt into a fresh SQLite knowledge base.
Learned learnDefault(const fs::path& dir, const SynthOptions& o = SynthOptions{}) {
  Learned l{loadTaskNamed("knot-tying"), {}, synthesizeKnotDemo(o).recording};
  const std::string url = "sqlite:" + (dir / "kb.sqlite").string();
  fs::remove(dir / "kb.sqlite");
  const auto store = storage::openStore(url);
  KnowledgeBase kb(*store);
  const LearnOutcome out = learnDemonstration(l.task, l.demo);
  EXPECT_TRUE(out.accepted) << out.reason;
  kb.save(l.task, "default", l.demo, out);
  l.knowledge = kb.knowledge(l.task);
  return l;
}

PlacementDrawer drawerOf(const Learned& l, const PlacementOptions& o, std::uint64_t seed) {
  const model::SetUp setup = model::SetUp::loadNamed("default");
  return {l.knowledge, taskStartOf(l.task, l.demo, l.knowledge, setup), setup, o, seed};
}

SceneSpec specOf(const model::Scene& scene) {
  SceneSpec s;
  for (const auto& [id, t] : scene.tracks) {
    s.poses[id] = t.basis_T_tip;
    s.grips[id] = t.grip_closed ? 1 : 0;
  }
  s.thread_end = scene.thread_end_mm;
  s.obstacles = nlohmann::json::parse(sceneJson(scene).at("obstacles").dump());
  return s;
}

class SkillPlacement : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(tempDir("placement"));
    learned_ = new Learned(learnDefault(*dir_));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete learned_;
    delete dir_;
  }
  static fs::path* dir_;
  static Learned* learned_;
};
fs::path* SkillPlacement::dir_ = nullptr;
Learned* SkillPlacement::learned_ = nullptr;

TEST_F(SkillPlacement, TheSetUpsSitusAxisIsTheSearchedPlacementsAxis) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  EXPECT_LT((setup.situs_task_x - reachablePlacement(setup).linear().col(0)).norm(), 1e-8);
}

TEST_F(SkillPlacement, ScenesAreTheDemonstrationCarriedRigidlyIntoTheFrameApplyRebuilds) {
  const Learned& l = *learned_;
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const PrepareResult pr = prepare(l.task, l.demo);
  ASSERT_TRUE(pr.reason.empty()) << pr.reason;
  const Eigen::Isometry3d demo_frame = pr.prepared.basis_T_task;
  PlacementOptions o;  // 20 deg, 25 mm, obstacles on every other placement
  PlacementDrawer d = drawerOf(l, o, 7);
  PlacementDrawer again = drawerOf(l, o, 7);
  const Vec situs_x = setup.situs_task_x;
  for (int i = 0; i < 12; ++i) {
    const Placement p = d.next();
    SCOPED_TRACE("placement " + std::to_string(i));
    EXPECT_EQ(p.index, i);
    const Vec r = p.scene.track(1).basis_T_tip.translation(), lft = p.scene.track(2).basis_T_tip.translation();
    // The frame apply builds from the scene (the tests' own frameOf) is the placement's.
    EXPECT_TRUE(frameOf(r, lft).isApprox(p.basis_T_task, 1e-9));
    // Relative to that frame every learned track starts as in the demonstration relative to its frame.
    for (int id : {1, 2}) {
      const Eigen::Isometry3d placed = p.basis_T_task.inverse() * p.scene.track(id).basis_T_tip;
      const Signal& s = pr.prepared.signals.at(id);
      const double t0 = pr.prepared.spans.at(id).t0;
      EXPECT_LT((placed.translation() - demo_frame.inverse() * s.positionAt(t0)).norm(), 1e-9);
      EXPECT_LT(Quat(placed.linear()).angularDistance(Quat(demo_frame.linear().transpose() * s.q[s.index(t0)])), 1e-9);
    }
    // The assistant's jaws lie along its port-to-tip line; grips as demonstrated.
    const Vec tip3 = p.scene.track(3).basis_T_tip.translation();
    EXPECT_LT((p.scene.track(3).basis_T_tip.linear().col(0) - (tip3 - setup.track(3).port_mm).normalized()).norm(),
              1e-9);
    EXPECT_LT((p.scene.thread_end_mm - tip3).norm(), 1e-12);
    EXPECT_TRUE(p.scene.track(1).grip_closed);
    EXPECT_FALSE(p.scene.track(2).grip_closed);
    // Within the tilt and shift asked for: the x axis turned by at most the tilt.
    const double turn = std::acos(std::clamp(p.basis_T_task.linear().col(0).dot(situs_x), -1.0, 1.0)) * 180.0 / M_PI;
    EXPECT_LE(turn, o.tilt_max_deg + 1e-9);
    EXPECT_LE(p.shift_mm.norm(), o.shift_max_mm + 1e-9);
    // Every start reachable by the arm's IK.
    for (const auto& [id, t] : p.scene.tracks)
      EXPECT_TRUE(setup.track(id).kinematics().solve(t.basis_T_tip, {setup.track(id).home, {}}).ok) << id;
    // Obstacles on every other placement, on a learned 2d path, clear of the ends.
    ASSERT_EQ(p.scene.obstacles.size(), i % 2 == 1 ? 1U : 0U);
    if (i % 2 == 1) {
      const Vec c = p.scene.obstacles[0].center_mm;
      double nearest = 1e9;
      for (const char* id : {"1.2", "1.3"}) {
        const std::vector<Vec> path = learnedPath(l.knowledge.at("tasklets").at(id), p.basis_T_task);
        for (const Vec& q : path) nearest = std::min(nearest, (q - c).norm());
        EXPECT_GE((c - path.front()).norm(), 6.0 - 1e-9);
        EXPECT_GE((c - path.back()).norm(), 6.0 - 1e-9);
      }
      EXPECT_LT(nearest, 1e-9);
    }
    // The same seed, the same sequence.
    const Placement q = again.next();
    EXPECT_TRUE(q.basis_T_task.isApprox(p.basis_T_task, 1e-15));
    EXPECT_EQ(q.scene.obstacles.size(), p.scene.obstacles.size());
  }
}

TEST_F(SkillPlacement, WhereTheDemonstrationWasRecordedDoesNotMatter) {
  // Turned about the vertical and shifted: the task frame keeps basis up (its y), so a recording turned so is
  // the same knot in its frame (a tilted one is not: its frame's roll follows up, not the knot). Without tremor
  // (which the synthesizer adds in the basis, unturned) the two recordings are the same motion.
  SynthOptions still;
  still.tremor_mm = 0.0;
  SynthOptions moved = still;
  moved.rotation = Quat(Eigen::AngleAxisd(0.7, Vec::UnitY()));
  moved.translation = Vec(140.0, 870.0, -60.0);
  for (const char* sub : {"still", "moved"}) fs::create_directories(*dir_ / sub);
  const Learned l = learnDefault(*dir_ / "still", still);
  const Learned m = learnDefault(*dir_ / "moved", moved);
  PlacementOptions situs;
  situs.base = PlacementBase::kSitus;
  PlacementDrawer a = drawerOf(l, situs, 3);
  PlacementDrawer b = drawerOf(m, situs, 3);
  for (int i = 0; i < 4; ++i) {
    const Placement p = a.next(), q = b.next();
    for (const auto& [id, t] : p.scene.tracks) {
      EXPECT_LT((t.basis_T_tip.translation() - q.scene.track(id).basis_T_tip.translation()).norm(), 1e-6) << id;
      EXPECT_LT(Quat(t.basis_T_tip.linear()).angularDistance(Quat(q.scene.track(id).basis_T_tip.linear())), 1e-8);
    }
    ASSERT_EQ(p.scene.obstacles.size(), q.scene.obstacles.size());
    for (std::size_t k = 0; k < p.scene.obstacles.size(); ++k) {
      EXPECT_LT((p.scene.obstacles[k].center_mm - q.scene.obstacles[k].center_mm).norm(), 1e-6);
    }
  }
}

TEST_F(SkillPlacement, ADemonstrationMadeOnTheSetUpIsPlacedFromWhereItLay) {
  // Recorded in the set-up (the acceptance run's placement): its starts are reachable, so placements move it from
  // where it lay; synth-demo's default frame (120 mm above the basis origin) is not, so those start at the situs.
  SynthOptions o = demoOptions(100, reachablePlacement(aramis::model::SetUp::loadNamed("default")));
  const fs::path sub = *dir_ / "recorded";
  fs::create_directories(sub);
  const Learned recorded = learnDefault(sub, o);
  PlacementOptions still;
  still.tilt_max_deg = 0.0;
  still.shift_max_mm = 0.0;
  still.obstacles = PlacementObstacles::kNone;
  const Placement p = drawerOf(recorded, still, 1).next();
  EXPECT_TRUE(p.from_demonstration);
  const PrepareResult pr = prepare(recorded.task, recorded.demo);
  for (int id : {1, 2}) {
    const Signal& s = pr.prepared.signals.at(id);
    EXPECT_LT((p.scene.track(id).basis_T_tip.translation() - s.positionAt(pr.prepared.spans.at(id).t0)).norm(), 1e-9);
  }
  EXPECT_FALSE(drawerOf(*learned_, still, 1).next().from_demonstration);
  still.base = PlacementBase::kSitus;
  EXPECT_FALSE(drawerOf(recorded, still, 1).next().from_demonstration);
  still.base = PlacementBase::kDemonstration;  // where no arm reaches: no placement
  PlacementDrawer out_of_reach = drawerOf(*learned_, still, 1);
  EXPECT_THROW(out_of_reach.next(), std::runtime_error);
}

TEST_F(SkillPlacement, OptionsOutOfRangeAndAnUnpreparedDemonstrationAreRefused) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const TaskStart start = taskStartOf(learned_->task, learned_->demo, learned_->knowledge, setup);
  const std::vector<std::tuple<double, double, int>> bad = {
      {-1.0, 0.0, 5}, {91.0, 0.0, 5}, {0.0, 201.0, 5}, {std::nan(""), 0.0, 5}, {0.0, 0.0, 0}};
  for (const auto& [tilt, shift, draws] : bad) {
    PlacementOptions o;
    o.tilt_max_deg = tilt;
    o.shift_max_mm = shift;
    o.max_draws = draws;
    EXPECT_THROW(PlacementDrawer(learned_->knowledge, start, setup, o, 1), std::invalid_argument);
  }
  io::Recording empty = learned_->demo;
  for (auto& [id, s] : empty.tracks) s.resize(3);
  EXPECT_THROW(taskStartOf(learned_->task, empty, learned_->knowledge, setup), std::invalid_argument);
}

// ---- The criteria ----

class SkillCriteria : public SkillPlacement {
 protected:
  static CriteriaLimits limits() {
    CriteriaLimits c;
    c.tip_speed_max_mm_s = trajectory::PlanningConfig::loadNamed("default").tip_speed_max_mm_s;
    return c;
  }
  static std::set<std::string> failing(const SkillResult& r, const model::Scene& s) {
    std::set<std::string> out;
    for (const CriterionResult& c : checkCriteria(r, s, learned_->knowledge, limits()))
      if (c.applies && !c.passed) out.insert(c.name);
    return out;
  }
};

TEST_F(SkillCriteria, AgreeWithTheTestsOwnChecksOnPlacedScenes) {
  const Instantiator inst(learned_->task, loadInstantiationSettings(learned_->task));
  PlacementDrawer d = drawerOf(*learned_, PlacementOptions{}, 11);
  int ok = 0;
  for (int i = 0; i < 6; ++i) {
    const Placement p = d.next();
    const SkillResult r = inst.apply(learned_->knowledge, p.scene);
    if (!r.ok) continue;
    ++ok;
    const std::vector<CriterionResult> cs = checkCriteria(r, p.scene, learned_->knowledge, limits());
    ASSERT_EQ(cs.size(), 9U);
    for (const CriterionResult& c : cs) EXPECT_TRUE(!c.applies || c.passed) << i << " " << c.name << " " << c.detail;
    EXPECT_EQ(cs.back().applies, p.scene.obstacles.empty());
    expectCorrect(r.recording, r.primitives, specOf(p.scene), learned_->knowledge, "placement " + std::to_string(i));
  }
  EXPECT_GE(ok, 4);
}

TEST_F(SkillCriteria, EachFailsWhenItsPropertyIsBroken) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const model::Scene scene =
      sceneAt(taskStartOf(learned_->task, learned_->demo, learned_->knowledge, setup), setup,
              situsPlacement(setup, taskStartOf(learned_->task, learned_->demo, learned_->knowledge, setup).centre));
  const SkillResult good =
      Instantiator(learned_->task, loadInstantiationSettings(learned_->task)).apply(learned_->knowledge, scene);
  ASSERT_TRUE(good.ok) << good.reason;
  ASSERT_TRUE(failing(good, scene).empty());
  auto span = [&](int track, int index) { return spanOf(good.primitives, track, index); };
  auto damaged = [&](auto change) {
    SkillResult r = good;
    change(r.recording.tracks);
    return failing(r, scene);
  };
  using Tracks = std::map<int, std::vector<io::TrajectorySample>>;
  EXPECT_TRUE(damaged([](Tracks& t) { t.at(1).front().position.x() += 0.01; }).count("start_pose"));
  EXPECT_TRUE(damaged([](Tracks& t) { t.at(2).erase(t.at(2).begin() + 40); }).count("sample_gap_s"));
  EXPECT_TRUE(damaged([](Tracks& t) { t.at(3)[60].position.y() += 5.0; }).count("tip_speed_mm_s"));
  const Span w = span(1, 3);
  EXPECT_TRUE(damaged([&](Tracks& t) {
                for (std::size_t i = 0; i < t.at(1).size(); ++i)
                  if (t.at(1)[i].t >= w.t0 && t.at(1)[i].t <= w.t1)
                    t.at(1)[i].position = t.at(2)[i].position + Vec(0, 8, 0);
              }).count("winding_turns"));
  EXPECT_TRUE(damaged([](Tracks& t) {
                for (auto& s : t.at(3)) s.position.x() += 10.0;
              }).count("hand_over_mm"));
  EXPECT_TRUE(damaged([](Tracks& t) { t.at(2).back().grip = 1.0; }).count("pull_apart_mm"));
  const Span f = span(1, 5);
  EXPECT_TRUE(damaged([&](Tracks& t) {
                for (std::size_t i = 0; i < t.at(1).size(); ++i)
                  if (t.at(1)[i].t > f.t0) t.at(1)[i].position = t.at(2)[i].position + Vec(0, 2, 0);
              }).count("pull_apart_mm"));
  const Span s12 = span(1, 2);
  const std::set<std::string> shifted = damaged([&](Tracks& t) {
    for (auto& x : t.at(1))
      if (x.t >= s12.t0 - 1e-9 && x.t <= s12.t1 + 1e-9) x.position.z() += 3.0;
  });
  EXPECT_TRUE(shifted.count("2d_end_mm"));
  EXPECT_TRUE(shifted.count("2d_frechet_mm"));
  // A scene obstacle round a sample: the samples inside count, and the shape criterion no longer applies.
  model::Scene blocked = scene;
  model::SceneObstacle o;
  o.center_mm = good.recording.tracks.at(1)[200].position;
  o.radius_mm = 1.0;
  blocked.obstacles.push_back(o);
  const std::vector<CriterionResult> cs = checkCriteria(good, blocked, learned_->knowledge, limits());
  ASSERT_EQ(cs[6].name, "samples_in_obstacles");
  EXPECT_FALSE(cs[6].passed);
  EXPECT_GE(cs[6].value, 1.0);
  EXPECT_FALSE(cs.back().applies);
}

TEST(SkillCriteriaGeometry, FrechetAndWindingMatchWorkedCases) {
  // Two parallel segments 1 mm apart: Frechet 1; a reversed copy: the ends must swap, so its length.
  const std::vector<Vec> a{Vec(0, 0, 0), Vec(10, 0, 0)}, b{Vec(0, 1, 0), Vec(10, 1, 0)};
  EXPECT_NEAR(frechetDistance(a, b, 0.25), 1.0, 1e-12);
  EXPECT_NEAR(frechetDistance(a, {Vec(10, 0, 0), Vec(0, 0, 0)}, 0.25), 10.0, 1e-12);
  // Two and a quarter turns round the z axis, then the same about a moving centre.
  std::vector<Vec> p, c, ax;
  for (int i = 0; i <= 900; ++i) {
    const double t = 2.25 * 2 * M_PI * i / 900.0;
    c.push_back(Vec(0.01 * i, 0, 0));
    p.push_back(c.back() + Vec(std::cos(t), std::sin(t), 0.1 * i));
    ax.push_back(Vec(0, 0, 1));
  }
  EXPECT_NEAR(windingNumber(p, c, ax), 2.25, 1e-9);
  for (Vec& x : ax) x = -x;
  EXPECT_NEAR(windingNumber(p, c, ax), -2.25, 1e-9);
}

// ---- The CLI ----

class SkillEvaluateCli : public SkillPlacement {
 protected:
  static void SetUpTestSuite() {
    SkillPlacement::SetUpTestSuite();
    io::writeTrajectoryCsv((*dir_ / "demo.csv").string(), learned_->demo);
    const auto r = runCli("skill learn --task knot-tying --demo " + (*dir_ / "demo.csv").string() + " --db " + db());
    EXPECT_EQ(r.code, 0) << r.out << test::cliStderr();
  }
  static std::string db() { return "sqlite:" + (*dir_ / "cli.sqlite").string(); }
  static std::string path(const std::string& name) { return (*dir_ / name).string(); }
};

std::string fileText(const std::string& f) {
  std::ostringstream s;
  s << std::ifstream(f).rdbuf();
  return s.str();
}

TEST_F(SkillEvaluateCli, TheShippedExampleSceneTakesTheDefaultDemonstrationsKnot) {
  const std::string shipped = aramis::model::resolveModel("scenes", "knot-tying").string();
  EXPECT_EQ(fileText(shipped), fileText(std::string(ARAMIS_TEST_DATA_DIR) + "/scenes/knot_default.json"));
  const auto r =
      runCli("skill apply --task knot-tying --db " + db() + " --scene " + shipped + " --out " + path("ex.csv"));
  ASSERT_EQ(r.code, 0) << r.out << test::cliStderr();
  std::vector<InstantiatedPrimitive> prims;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  for (const auto& p : out.at("primitives"))
    prims.push_back({{p.at("track").get<int>(), p.at("index").get<int>()},
                     TaskletType::kLinear,
                     p.at("t0").get<double>(),
                     p.at("t1").get<double>()});
  const io::Recording rec = io::readTrajectoryCsv(path("ex.csv"));
  SceneSpec spec = specOf(model::Scene::load(shipped));
  ASSERT_EQ(spec.obstacles.size(), 2U);  // a sphere and a cube on the winding's way
  for (auto& [id, p] : spec.poses) {     // the CSV's 9 digits (as in apply_cli_test.cpp)
    p.translation() = rec.tracks.at(id).front().position;
    p.linear() = rec.tracks.at(id).front().orientation.toRotationMatrix();
  }
  expectCorrect(rec, prims, spec, learned_->knowledge, "shipped example");
}

TEST_F(SkillEvaluateCli, EvaluateWritesEveryPlacementAndItsScenesReproduce) {
  const auto r =
      runCli("skill evaluate --task knot-tying --db " + db() + " --placements 4 --seed 5 --out " + path("ev"));
  ASSERT_EQ(r.code, 0) << r.out << test::cliStderr();
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("placements"), 4);
  EXPECT_FALSE(j.contains("outcomes"));
  const auto full = nlohmann::json::parse(std::ifstream(path("ev/evaluation.json")));
  ASSERT_EQ(full.at("outcomes").size(), 4U);
  int successes = 0;
  for (const auto& o : full.at("outcomes")) {
    successes += o.at("success").get<bool>() ? 1 : 0;
    char name[32];
    std::snprintf(name, sizeof name, "ev/scene_%03d.json", o.at("placement").get<int>());
    const auto a =
        runCli("skill apply --task knot-tying --db " + db() + " --scene " + path(name) + " --out " + path("again.csv"));
    EXPECT_EQ(a.code == 0, o.at("instantiated").get<bool>()) << name << " " << a.out;
  }
  EXPECT_EQ(j.at("successes"), successes);
  EXPECT_GE(successes, 3);
  std::istringstream csv(fileText(path("ev/placements.csv")));
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 4);
  // The figure: a bar per criterion plus the overall one, a range per tasklet, two bars per sync tasklet.
  const std::string svg = fileText(path("ev/evaluation.svg"));
  auto groups = [&svg](const std::string& cls) {
    std::size_t n = 0;
    for (std::size_t at = svg.find(cls); at != std::string::npos; at = svg.find(cls, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(groups("class=\"criterion\""), full.at("criteria").size() + 1);
  EXPECT_EQ(groups("class=\"duration\""), full.at("durations").size());
  EXPECT_EQ(groups("class=\"sync\""), full.at("sync").size());
  EXPECT_GE(full.at("sync").size(), 1U);
  EXPECT_EQ(fileText(path("ev/evaluation.png")).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // `skill place` draws the same sequence: its placement 3 is evaluate's.
  const auto p =
      runCli("skill place --task knot-tying --db " + db() +
             " --seed 5 --index 3 --tilt-deg 20 --shift-mm 25 --obstacles alternate --out " + path("p3.json"));
  ASSERT_EQ(p.code, 0) << test::cliStderr();
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(path("p3.json"))),
            nlohmann::json::parse(std::ifstream(path("ev/scene_003.json"))));
}

TEST_F(SkillEvaluateCli, BadArgumentsAreExit2AndWriteNothing) {
  const std::string base = "skill evaluate --task knot-tying --db " + db() + " --out " + path("bad") + " ";
  for (const char* extra : {"--obstacles some", "--base here", "--placements 0", "--tilt-deg 91", "--shift-mm -1",
                            "--seed x", "--backend vulkan"}) {
    const auto r = runCli(base + extra);
    EXPECT_EQ(r.code, 2) << extra;
    EXPECT_FALSE(fs::exists(path("bad"))) << extra;
  }
  const auto empty = runCli("skill evaluate --task knot-tying --db sqlite:" + path("empty.sqlite"));
  EXPECT_EQ(empty.code, 2);
  EXPECT_NE(test::cliStderr().find("--db"), std::string::npos) << test::cliStderr();
  const auto place =
      runCli("skill place --task knot-tying --db " + db() + " --out " + path("bad.json") + " --demo /nonexistent.csv");
  EXPECT_EQ(place.code, 2);
  EXPECT_FALSE(fs::exists(path("bad.json")));
}

}  // namespace
}  // namespace aramis::skill::apply_test
