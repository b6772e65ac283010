// Issue 17, "Learn, then apply": the independent generator's valid knot demonstrations (tests/data/knot-demos-sample,
// README.md there) are each learnt into a temporary SQLite knowledge base and applied in both of their scenes (the
// demonstration's initial condition moved; scene1 with a 4 mm sphere on the moved 1.2 path). Every point of
// "What a correct instantiation shows" (docs/skill.md) is checked by apply_support.hpp's own code; the figures of
// each case are printed (docs/skill.md "Learn, then apply").
#include <cstdio>
#include <sstream>

#include "apply_support.hpp"

#ifndef ARAMIS_KNOT_SAMPLE_DIR
#error "ARAMIS_KNOT_SAMPLE_DIR (the decompressed sample CSVs) must be defined"
#endif
#ifndef ARAMIS_KNOT_SCENE_DIR
#error "ARAMIS_KNOT_SCENE_DIR (the sample's scene files) must be defined"
#endif

namespace aramis::skill::apply_test {
namespace {

Vec vec3(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

// The scene file (docs/formats/scene.md) as the criteria's SceneSpec, read here rather than through the instantiator.
SceneSpec specOf(const fs::path& file) {
  nlohmann::json j;
  std::ifstream(file) >> j;
  SceneSpec s;
  for (const auto& [id, t] : j.at("tracks").items()) {
    const nlohmann::json& p = t.at("pose");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = vec3(p);
    pose.linear() = Quat(p.at(3).get<double>(), p.at(4).get<double>(), p.at(5).get<double>(), p.at(6).get<double>())
                        .normalized()
                        .toRotationMatrix();
    s.poses[std::stoi(id)] = pose;
    s.grips[std::stoi(id)] = t.at("grip").get<int>();
  }
  if (j.contains("obstacles")) s.obstacles = j.at("obstacles");
  if (j.contains("thread_end")) s.thread_end = vec3(j.at("thread_end"));
  return s;
}

// The knot skill learnt from one demonstration, stored in and read back from a SQLite knowledge base.
nlohmann::json learnSample(const Task& task, const std::string& demo, const fs::path& dir) {
  const io::Recording rec = io::readTrajectoryCsv(fs::path(ARAMIS_KNOT_SAMPLE_DIR) / (demo + ".csv"));
  const LearnOutcome out = learnDemonstration(task, rec);
  EXPECT_TRUE(out.accepted) << demo << ": " << out.reason;
  fs::remove(dir / "kb.sqlite");
  const auto store = storage::openStore("sqlite:" + (dir / "kb.sqlite").string());
  KnowledgeBase kb(*store);
  kb.save(task, demo, rec, out);
  return kb.knowledge(task);
}

const io::TrajectorySample& at(const std::vector<io::TrajectorySample>& s, double t) { return s[indexAt(s, t)]; }

// The figures of one instantiated case (computed here, from the SKILL recording and the knowledge): the winding
// number during 1.3, the grasp distance at the close of 2.3, the tips' distance at the start and end of 1.5, the 2d
// ends' distance from their learned ends and (without obstacles) their Frechet distances, the closest tip to an
// obstacle, the fastest tip, and how far the left jaw waits off the learned end of 2.1 along its axis (the hold-back).
std::string figures(const SkillResult& r, const SceneSpec& scene, const nlohmann::json& knowledge) {
  const auto& right = r.recording.tracks.at(1);
  const auto& left = r.recording.tracks.at(2);
  const auto& assistant = r.recording.tracks.at(3);
  std::ostringstream o;
  o.precision(3);
  o << "winding " << windingDuring13(r.recording, r.primitives);
  const double close = spanOf(r.primitives, 2, 3).t1;
  o << "; grasp " << (at(left, close).position - at(assistant, close).position).norm() << " mm";
  const Span f = spanOf(r.primitives, 1, 5);
  o << "; tips in 1.5 " << (at(right, f.t0).position - at(left, f.t0).position).norm() << " -> "
    << (at(right, f.t1).position - at(left, f.t1).position).norm() << " mm";
  const Eigen::Isometry3d frame = frameOf(scene.poses.at(1).translation(), scene.poses.at(2).translation());
  for (const char* id : {"1.2", "1.3"}) {
    const nlohmann::json& k = knowledge.at("tasklets").at(id);
    const Span sp = spanOf(r.primitives, 1, id[2] - '0');
    const std::vector<Vec> learned = learnedPath(k, frame);
    o << "; " << id << " end " << (at(right, sp.t1).position - learned.back()).norm() << " mm";
    if (!scene.obstacles.empty()) continue;
    std::vector<Vec> inst;
    for (const auto& s : right)
      if (s.t >= sp.t0 - 1e-9 && s.t <= sp.t1 + 1e-9) inst.push_back(s.position);
    o << ", Frechet " << discreteFrechet(densify(inst, 0.25), densify(learned, 0.25)) << " mm";
  }
  double nearest = 1e9, fastest = 0.0;
  for (const auto& [id, s] : r.recording.tracks)
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (const auto& ob : scene.obstacles)
        if (ob.at("type") == "sphere")
          nearest = std::min(nearest, (s[i].position - vec3(ob.at("center"))).norm() - ob.at("radius").get<double>());
      if (i > 0) fastest = std::max(fastest, (s[i].position - s[i - 1].position).norm() / (s[i].t - s[i - 1].t));
    }
  if (!scene.obstacles.empty()) o << "; nearest tip to the sphere " << nearest << " mm";
  o << "; fastest tip " << fastest << " mm/s";
  const nlohmann::json& e21 = knowledge.at("tasklets").at("2.1").at("end");
  const Vec learned21 = frame * vec3(e21.at("p"));
  const io::TrajectorySample& waits = at(left, spanOf(r.primitives, 2, 1).t1);
  o << "; left held back " << (learned21 - waits.position).dot(waits.orientation * Vec::UnitX()) << " mm";
  return o.str();
}

class SkillApplySample : public ::testing::TestWithParam<std::string> {};

TEST_P(SkillApplySample, LearntThenAppliedInBothScenesMeetsEveryCriterion) {
  const std::string demo = GetParam();
  const Task task = loadTaskNamed("knot-tying");
  const fs::path dir = tempDir("sample_" + demo);
  const nlohmann::json knowledge = learnSample(task, demo, dir);
  ASSERT_TRUE(knowledge.contains("tasklets"));
  const Instantiator inst(task, loadInstantiationSettings(task), cpuVobsBackend(1));
  for (const int s : {0, 1}) {
    const fs::path file = fs::path(ARAMIS_KNOT_SCENE_DIR) / (demo + ".scene" + std::to_string(s) + ".json");
    const SceneSpec spec = specOf(file);
    const SkillResult r = inst.apply(knowledge, model::Scene::load(file));
    const std::string label = demo + " scene" + std::to_string(s);
    ASSERT_TRUE(r.ok) << label << ": " << r.reason;
    expectCorrect(r.recording, r.primitives, spec, knowledge, label);
    std::printf("[ figures  ] %s: %s\n", label.c_str(), figures(r, spec, knowledge).c_str());
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Valid, SkillApplySample,
                         ::testing::Values("demo00_valid", "demo03_valid", "demo04_valid", "demo05_valid",
                                           "demo07_valid"));

// The released assistant draws back along the line to its port (task key 3.3 apply.withdraw_mm): at the end its tip
// lies withdraw_mm nearer the port than where it opened, on that line, so that the left jaw's pull (2.4) keeps clear
// of its shaft.
TEST(SkillApplySampleRelease, TheAssistantDrawsBackAlongItsPortLineOnceOpen) {
  const Task task = loadTaskNamed("knot-tying");
  const InstantiationSettings settings = loadInstantiationSettings(task);
  const double withdraw = settings.programmed.at("3.3").withdraw_mm;
  ASSERT_GT(withdraw, 0.0);
  const fs::path dir = tempDir("sample_release");
  const nlohmann::json knowledge = learnSample(task, "demo00_valid", dir);
  const fs::path file = fs::path(ARAMIS_KNOT_SCENE_DIR) / "demo00_valid.scene0.json";
  const SkillResult r = Instantiator(task, settings, cpuVobsBackend(1)).apply(knowledge, model::Scene::load(file));
  ASSERT_TRUE(r.ok) << r.reason;
  const auto& assistant = r.recording.tracks.at(3);
  const Span release = spanOf(r.primitives, 3, 3);
  const Vec opened = at(assistant, release.t0).position, last = assistant.back().position;
  const Vec port = model::SetUp::loadNamed("default").track(3).port_mm;
  EXPECT_NEAR((port - opened).norm() - (port - last).norm(), withdraw, 1e-6);
  EXPECT_LT((last - opened).cross((port - opened).normalized()).norm(), 1e-6);
  EXPECT_GT(at(assistant, release.t0 - 0.05).grip, 0.5);  // holds the thread end until the release
  EXPECT_LT(at(assistant, release.t0 + 0.05).grip, 0.5);
  fs::remove_all(dir);
}

// The sync hold-back (docs/skill.md "Instantiation", step 8) on a scene that needs it: demo07's winding lays the
// right tip behind the left one, so the right shaft meets the left shaft during 1.3. With the hold-back the skill
// meets every criterion and the left jaw waits back along its axis; without it (sync_retract_mm 0) the scene is
// refused naming the two shafts. (The acceptance scenes of the project's own synthesizer no longer need this route:
// tests/skill/apply_route_test.cpp.)
TEST(SkillApplySampleRoute, TheSyncPartnerHeldBackKeepsTheShaftsApartWhereTheDemonstrationCrossedThem) {
  const Task task = loadTaskNamed("knot-tying");
  const InstantiationSettings settings = loadInstantiationSettings(task);
  const fs::path dir = tempDir("sample_holdback");
  const nlohmann::json knowledge = learnSample(task, "demo07_valid", dir);
  const fs::path file = fs::path(ARAMIS_KNOT_SCENE_DIR) / "demo07_valid.scene0.json";
  const SkillResult held = Instantiator(task, settings, cpuVobsBackend(1)).apply(knowledge, model::Scene::load(file));
  ASSERT_TRUE(held.ok) << held.reason;
  expectCorrect(held.recording, held.primitives, specOf(file), knowledge, "demo07 scene0");
  InstantiationSettings off = settings;
  off.sync_retract_mm = 0.0;
  const SkillResult refused = Instantiator(task, off, cpuVobsBackend(1)).apply(knowledge, model::Scene::load(file));
  ASSERT_FALSE(refused.ok);
  EXPECT_NE(refused.reason.find("right.shaft / left.shaft"), std::string::npos) << refused.reason;
  fs::remove_all(dir);
}

// apply.threads spreads the maps and the final check over workers: the skill is the same sample for sample with 1
// and 3 workers (more than the tracks, so that one runs without a track), and so is the refusal, which the check
// finds at the earliest colliding sample whichever worker tests it.
TEST(SkillApplySampleThreads, TheSkillAndTheRefusalDoNotDependOnTheWorkers) {
  const Task task = loadTaskNamed("knot-tying");
  const fs::path dir = tempDir("sample_threads");
  const nlohmann::json knowledge = learnSample(task, "demo07_valid", dir);
  const model::Scene scene = model::Scene::load(fs::path(ARAMIS_KNOT_SCENE_DIR) / "demo07_valid.scene0.json");
  for (const double retract : {loadInstantiationSettings(task).sync_retract_mm, 0.0}) {
    std::vector<SkillResult> results;
    for (const int threads : {1, 3}) {
      InstantiationSettings settings = loadInstantiationSettings(task);
      settings.threads = threads;
      settings.sync_retract_mm = retract;
      results.push_back(Instantiator(task, settings).apply(knowledge, scene));
    }
    const SkillResult &one = results[0], &three = results[1];
    ASSERT_EQ(one.ok, three.ok);
    EXPECT_EQ(one.ok, retract > 0.0) << one.reason;  // without the hold-back: refused by a collision
    EXPECT_EQ(one.reason, three.reason);
    ASSERT_EQ(one.recording.tracks.size(), three.recording.tracks.size());
    for (const auto& [id, samples] : one.recording.tracks) {
      const auto& other = three.recording.tracks.at(id);
      ASSERT_EQ(samples.size(), other.size()) << "track " << id;
      for (std::size_t k = 0; k < samples.size(); ++k) {
        ASSERT_EQ(samples[k].t, other[k].t);
        ASSERT_EQ(samples[k].position, other[k].position) << "track " << id << " sample " << k;
        ASSERT_EQ(samples[k].orientation.coeffs(), other[k].orientation.coeffs());
        ASSERT_EQ(samples[k].grip, other[k].grip);
      }
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace aramis::skill::apply_test
