// Issue 9 diagnostic (label slow, disabled): instantiates chosen scenes of the 30-scene acceptance run
// (ARAMIS_SCENES="2,13,18,26"; default those four; "all": the 30) and prints each result; ARAMIS_SEED draws the scenes
// with another seed than the run's 2026 (scenes the instantiator was not tuned on).
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <set>
#include <sstream>

#include "apply_support.hpp"
#include "test_support.hpp"

namespace aramis::skill::apply_test {
namespace {

TEST(SkillApplyDiagnostic, DISABLED_ChosenScenesOfTheThirtyPrintTheirResult) {
  std::set<int> chosen{2, 13, 18, 26};
  if (const char* e = std::getenv("ARAMIS_SCENES"); e != nullptr && std::string(e) == "all") {
    chosen.clear();
    for (int i = 0; i < 30; ++i) chosen.insert(i);
  } else if (e != nullptr) {
    chosen.clear();
    std::stringstream ss(e);
    std::string item;
    while (std::getline(ss, item, ',')) chosen.insert(std::stoi(item));
  }
  const fs::path dir = tempDir("diag");
  const LearnedSkill learned = learnKnot(dir, 3);
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const Instantiator inst(learned.task, learned.settings);
  const char* seed = std::getenv("ARAMIS_SEED");
  test::Random rnd(seed != nullptr ? static_cast<std::uint64_t>(std::stoull(seed)) : 2026U);
  int ok = 0;
  for (int i = 0; i < 30; ++i) {
    const SceneSpec spec = acceptanceScene(learned, setup, rnd, i);
    if (!chosen.count(i)) continue;
    const model::Scene scene = model::Scene::load(writeScene(dir / ("scene" + std::to_string(i) + ".json"), spec));
    const SkillResult r = inst.apply(learned.knowledge, scene);
    std::cout << "scene " << i << ": " << (r.ok ? "ok" : r.reason) << std::endl;
    ok += r.ok ? 1 : 0;
    if (r.ok) expectCorrect(r.recording, r.primitives, spec, learned.knowledge, "scene " + std::to_string(i));
  }
  fs::remove_all(dir);
  std::cout << ok << " of " << chosen.size() << " instantiated" << std::endl;
  SUCCEED();
}

}  // namespace
}  // namespace aramis::skill::apply_test
