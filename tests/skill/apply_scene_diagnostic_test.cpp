// Issue 9 diagnostic (label slow, disabled): instantiates chosen scenes of the 30-scene acceptance run
// (ARAMIS_SCENES="2,13,18,26"; default those four) and prints each result.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <set>
#include <sstream>

#include "../unit/test_support.hpp"
#include "apply_support.hpp"

namespace aramis::skill::apply_test {
namespace {

TEST(SkillApplyDiagnostic, DISABLED_ChosenScenesOfTheThirtyPrintTheirResult) {
  std::set<int> chosen{2, 13, 18, 26};
  if (const char* e = std::getenv("ARAMIS_SCENES")) {
    chosen.clear();
    std::stringstream ss(e);
    std::string item;
    while (std::getline(ss, item, ',')) chosen.insert(std::stoi(item));
  }
  const fs::path dir = tempDir("diag");
  const LearnedSkill learned = learnKnot(dir, 3);
  const aramis::SetUp setup = aramis::SetUp::loadNamed("default");
  const Instantiator inst(learned.task, learned.settings);
  test::Random rnd(2026);
  for (int i = 0; i < 30; ++i) {
    const SceneSpec spec = acceptanceScene(learned, setup, rnd, i);
    if (!chosen.count(i)) continue;
    const Scene scene = Scene::load(writeScene(dir / ("scene" + std::to_string(i) + ".json"), spec));
    const SkillResult r = inst.apply(learned.knowledge, scene);
    std::cout << "scene " << i << ": " << (r.ok ? "ok" : r.reason) << std::endl;
    if (r.ok) expectCorrect(r.recording, r.primitives, spec, learned.knowledge, "scene " + std::to_string(i));
  }
  fs::remove_all(dir);
  SUCCEED();
}

}  // namespace
}  // namespace aramis::skill::apply_test
