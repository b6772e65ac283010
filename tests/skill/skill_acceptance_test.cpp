// Acceptance of the learning on synthesized knot-tying demonstrations (docs/skill.md):
// across rates, task-frame poses, tremor, speed variation, idle chunks and time
// origins, every valid demonstration is accepted with each tasklet's end inside its
// ground-truth window, every faulty one is rejected naming the right tasklet, and the
// hesitation / gripper-toggle demonstrations that the thesis' greedy scan mis-segments
// are segmented correctly.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "aramis/skill/demo_synth.hpp"
#include "aramis/skill/features.hpp"
#include "aramis/skill/learner.hpp"
#include "test_support.hpp"

namespace aramis::skill {
namespace {

enum class Kind { kValid, kHesitation, kToggle, kMissingGrasp, kNonPlanar, kTruncated };
const char* name(Kind k) {
  switch (k) {
    case Kind::kValid: return "valid";
    case Kind::kHesitation: return "hesitation";
    case Kind::kToggle: return "toggle";
    case Kind::kMissingGrasp: return "missing grasp";
    case Kind::kNonPlanar: return "non-planar winding";
    case Kind::kTruncated: return "truncated";
  }
  return "?";
}

SynthOptions randomOptions(std::uint64_t seed, Kind kind, test::Random& rng) {
  SynthOptions o;
  o.seed = seed;
  o.rate_hz = std::array{100.0, 120.0, 200.0, 333.0, 500.0, 1000.0}[seed % 6];
  // Any heading about the vertical, tilts up to 25 degrees.
  o.rotation = Eigen::AngleAxisd(rng.uniform(-3.14, 3.14), Eigen::Vector3d::UnitY()) *
               Eigen::AngleAxisd(rng.uniform(-0.44, 0.44), Eigen::Vector3d::UnitX()) *
               Eigen::AngleAxisd(rng.uniform(-0.44, 0.44), Eigen::Vector3d::UnitZ());
  o.translation = Eigen::Vector3d(rng.uniform(-200, 200), rng.uniform(50, 300), rng.uniform(-200, 200));
  o.time_offset_s = rng.uniform(-50, 5000);
  o.speed_variation = rng.uniform(0.0, 0.25);
  o.tremor_mm = rng.uniform(0.1, 0.5);
  o.idle_start_s = rng.uniform(0.5, 2.5);
  o.idle_end_s = rng.uniform(0.5, 2.5);
  o.pre_grasp = seed % 4 == 1;
  o.hesitation = kind == Kind::kHesitation;
  o.toggle = kind == Kind::kToggle;
  o.missing_grasp = kind == Kind::kMissingGrasp;
  o.non_planar = kind == Kind::kNonPlanar;
  o.truncated = kind == Kind::kTruncated;
  return o;
}

// Every learned tasklet decomposed, each end inside its window.
std::string segmentationError(const Decomposition& d, const SynthDemo& demo) {
  if (!d.accepted) return "rejected: " + d.reason;
  if (d.primitives.size() != demo.truth.size()) return "wrong number of primitives";
  for (const TruthWindow& w : demo.truth) {
    const PrimitiveSpan* p = nullptr;
    for (const PrimitiveSpan& s : d.primitives)
      if (s.id == w.id) p = &s;
    if (!p) return "no primitive for " + w.id.str();
    if (p->t1 < w.lo || p->t1 > w.hi)
      return w.id.str() + " ends at " + std::to_string(p->t1) + " outside [" + std::to_string(w.lo) + ", " +
             std::to_string(w.hi) + "]";
  }
  return {};
}

TEST(SkillAcceptance, SynthesizedDemonstrationsAcrossRatesPosesAndNoise) {
  const Task task = loadTaskNamed("knot-tying");
  test::Random rng(8);
  std::vector<Kind> kinds;
  for (int i = 0; i < 30; ++i) kinds.push_back(Kind::kValid);
  for (int i = 0; i < 10; ++i) kinds.push_back(Kind::kHesitation);
  for (int i = 0; i < 10; ++i) kinds.push_back(Kind::kToggle);
  for (int i = 0; i < 4; ++i) kinds.push_back(Kind::kMissingGrasp);
  for (int i = 0; i < 4; ++i) kinds.push_back(Kind::kNonPlanar);
  for (int i = 0; i < 4; ++i) kinds.push_back(Kind::kTruncated);
  std::map<Kind, std::array<int, 3>> counts;  // total, ours correct, greedy correct
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    const Kind kind = kinds[i];
    const SynthOptions o = randomOptions(1000 + i, kind, rng);
    const SynthDemo demo = synthesizeKnotDemo(o);
    const PrepareResult pr = prepare(task, demo.recording);
    ASSERT_TRUE(pr.reason.empty()) << pr.reason;
    const Decomposition ours = decompose(task, pr.prepared);
    const Decomposition greedy = decomposeGreedy(task, pr.prepared);
    auto& c = counts[kind];
    ++c[0];
    const std::string ctx =
        std::string(name(kind)) + " seed " + std::to_string(o.seed) + " rate " + std::to_string(o.rate_hz);
    if (demo.valid) {
      const std::string err = segmentationError(ours, demo);
      EXPECT_EQ(err, "") << ctx;
      c[1] += err.empty();
      c[2] += segmentationError(greedy, demo).empty();
      if (kind != Kind::kValid) {
        EXPECT_NE(segmentationError(greedy, demo), "") << "greedy scan succeeded: " << ctx;
      }
    } else {
      EXPECT_FALSE(ours.accepted) << ctx;
      bool named = false;
      for (const std::string& id : demo.expect_reason)
        named = named || ours.reason.find("tasklet " + id) != std::string::npos;
      if (kind == Kind::kNonPlanar) {  // the winding leaves its plane: a 2d plane fit of 1.2 or 1.3 fails
        named = ours.reason.find("plane-fit") != std::string::npos &&
                (ours.reason.find("tasklet 1.3") != std::string::npos ||
                 ours.reason.find("tasklet 1.2") != std::string::npos);
      }
      if (kind == Kind::kMissingGrasp || kind == Kind::kTruncated)
        named = named && ours.reason.find("missing event") != std::string::npos;
      EXPECT_TRUE(named) << ctx << ": " << ours.reason;
      c[1] += !ours.accepted && named;
      c[2] += !greedy.accepted;
    }
  }
  std::cout << "kind, demonstrations, decomposition correct, greedy scan correct\n";
  int total = 0;
  for (const auto& [k, c] : counts) {
    std::cout << name(k) << ", " << c[0] << ", " << c[1] << ", " << c[2] << "\n";
    total += c[0];
  }
  EXPECT_GE(total, 50);
}

TEST(SkillAcceptance, FeaturesOfAnAcceptedDemonstrationMatchTheSynthesizedGeometry) {
  const Task task = loadTaskNamed("knot-tying");
  test::Random rng(9);
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const SynthOptions o = randomOptions(seed, Kind::kValid, rng);
    const LearnOutcome out = learnDemonstration(task, synthesizeKnotDemo(o).recording);
    ASSERT_TRUE(out.accepted) << out.reason;
    for (const nlohmann::json& f : out.features) {
      const std::string id = f.at("tasklet");
      if (id == "1.3") {
        EXPECT_LT(f.at("plane").at("rms_mm").get<double>(), 0.5);
      }
      if (id == "2.2") {
        // The synthesizer's left hand follows as a point-mirrored copy scaled by 0.3.
        EXPECT_NEAR(f.at("similarity").at("scale").get<double>(), 0.3, 0.05);
        EXPECT_LT(f.at("affine").at("rms_mm").get<double>(), 0.5);
        EXPECT_TRUE(f.at("mapping") == "affine" || f.at("mapping") == "rnn");
      }
      if (id == "1.5" || id == "2.4") {
        EXPECT_NEAR(f.at("peak_force_n").get<double>(), 2.0, 0.6);
      }
      if (id == "1.1") {
        // Start pose relative to the task frame: the right tip starts at its origin.
        const auto p = f.at("start").at("p");
        EXPECT_LT(std::hypot(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()), 2.0);
      }
    }
  }
}

TEST(SkillAcceptance, KnowledgeAveragesLinearAndForceParameters) {
  const Task task = loadTaskNamed("knot-tying");
  test::Random rng(10);
  std::vector<DemoFeatures> demos;
  for (std::uint64_t seed = 20; seed < 23; ++seed) {
    const LearnOutcome out =
        learnDemonstration(task, synthesizeKnotDemo(randomOptions(seed, Kind::kValid, rng)).recording);
    ASSERT_TRUE(out.accepted) << out.reason;
    DemoFeatures f;
    for (const nlohmann::json& j : out.features) f[j.at("tasklet")] = j;
    demos.push_back(f);
  }
  const nlohmann::json k = combineKnowledge(task, demos);
  EXPECT_EQ(k.at("demonstrations"), 3);
  for (int axis = 0; axis < 3; ++axis) {
    double mean = 0;
    for (const DemoFeatures& d : demos)
      mean += d.at("2.3").at("end").at("p")[static_cast<std::size_t>(axis)].get<double>() / 3;
    EXPECT_NEAR(k.at("tasklets").at("2.3").at("end").at("p")[static_cast<std::size_t>(axis)].get<double>(), mean, 1e-9);
  }
  double force = 0;
  for (const DemoFeatures& d : demos) force += d.at("1.5").at("peak_force_n").get<double>() / 3;
  EXPECT_NEAR(k.at("tasklets").at("1.5").at("peak_force_n").get<double>(), force, 1e-9);
  EXPECT_TRUE(k.at("tasklets").at("1.3").contains("path2d"));
  EXPECT_TRUE(k.at("tasklets").at("2.2").contains("affine"));
}

}  // namespace
}  // namespace aramis::skill
