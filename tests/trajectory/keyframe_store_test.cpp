// Key-frame plans in the database (docs/formats/database.md, Store::saveKeyframePlan / loadKeyframePlan on SQLite):
// random programs survive the round trip through the store, and aramis-cli keyframes --db/--save/--from-db plans a
// stored program exactly as the file it came from.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "aramis/storage/store.hpp"
#include "aramis/trajectory/keyframe_plan.hpp"
#include "cli_runner.hpp"
#include "plan_support.hpp"

using namespace aramis;
using namespace aramis::trajectory;

namespace {

std::filesystem::path tempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("aramis_kfdb_" + std::to_string(::getpid()) + "_" + name);
}

std::string readText(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(KeyFrameStore, ProgramsSurviveTheSqliteStore) {
  const auto db = tempPath("plans.sqlite");
  std::filesystem::remove(db);
  test::Random rnd(95);
  {
    const auto store = storage::openStore("sqlite:" + db.string());
    std::vector<std::pair<storage::Id, KeyFrameProgram>> saved;
    for (int c = 0; c < 50; ++c) {
      KeyFrameProgram program;
      for (int p = 0; p < 1 + c % 3; ++p) {
        KeyFramePlan plan = test::freePlan(rnd, 2 + c % 5, c % 2 ? Interpolation::Linear : Interpolation::Spline,
                                           c % 3 ? Mode::Stop : Mode::NonStop);
        plan.track = p + 1;
        program.plans.push_back(plan);
      }
      saved.emplace_back(
          store->saveKeyframePlan("plan" + std::to_string(c), program.plans.front().track, keyFramesJson(program)),
          program);
    }
    for (const auto& [id, program] : saved) {
      const storage::KeyFramePlanRecord rec = store->loadKeyframePlan(id);
      const KeyFrameProgram back = parseKeyFrames(rec.json, "db");
      ASSERT_EQ(back.plans.size(), program.plans.size());
      // The store keeps the text as given, and it reads back to the same key-frames (17 significant digits in
      // the JSON; quaternions are renormalised on reading, hence the 1e-15).
      ASSERT_EQ(rec.json, keyFramesJson(program));
      for (std::size_t p = 0; p < back.plans.size(); ++p) {
        ASSERT_EQ(back.plans[p].track, program.plans[p].track);
        ASSERT_EQ(back.plans[p].keyframes.size(), program.plans[p].keyframes.size());
        for (std::size_t k = 0; k < back.plans[p].keyframes.size(); ++k) {
          const KeyFrame& x = back.plans[p].keyframes[k];
          const KeyFrame& y = program.plans[p].keyframes[k];
          ASSERT_EQ(x.t, y.t);
          ASSERT_EQ(x.pose.position_mm, y.pose.position_mm);
          ASSERT_LT((x.pose.orientation.coeffs() - y.pose.orientation.coeffs()).norm(), 1e-15);
          ASSERT_EQ(x.grip, y.grip);
        }
      }
    }
    EXPECT_EQ(store->listKeyframePlans().size(), saved.size());
  }
  std::filesystem::remove(db);
}

TEST(KeyFrameStore, CliSavesAndPlansAStoredProgram) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const auto db = tempPath("cli.sqlite");
  const auto kf = tempPath("kf.json"), a = tempPath("a.csv"), b = tempPath("b.csv");
  std::filesystem::remove(db);
  test::Random rnd(96);
  const KeyFramePlan plan =
      test::reachablePlan(rnd, setup.track(3), test::homeTip(setup.track(3)), 3, Interpolation::Spline, Mode::NonStop);
  saveKeyFrames(kf, KeyFrameProgram{{plan}});
  const std::string url = "sqlite:" + db.string();
  const auto saved =
      test::runCli("keyframes --in " + kf.string() + " --out " + a.string() + " --db " + url + " --save knot-approach");
  ASSERT_EQ(saved.code, 0) << test::cliStderr();
  const nlohmann::json s = nlohmann::json::parse(saved.out);
  ASSERT_TRUE(s.contains("plan_id"));
  const auto id = s["plan_id"].get<long long>();
  const auto loaded =
      test::runCli("keyframes --from-db " + std::to_string(id) + " --db " + url + " --out " + b.string());
  ASSERT_EQ(loaded.code, 0) << test::cliStderr();
  EXPECT_EQ(readText(a), readText(b));
  {
    const auto store = storage::openStore(url);
    const storage::KeyFramePlanRecord rec = store->loadKeyframePlan(id);
    EXPECT_EQ(rec.name, "knot-approach");
    EXPECT_EQ(rec.track, 3);
  }
  // An unknown id and a missing --db are bad input.
  EXPECT_EQ(test::runCli("keyframes --from-db 999 --db " + url + " --out " + b.string()).code, 2);
  EXPECT_EQ(test::runCli("keyframes --from-db 1 --out " + b.string()).code, 2);
  EXPECT_NE(test::cliStderr().find("--db"), std::string::npos);
  for (const auto& f : {db, kf, a, b}) std::filesystem::remove(f);
}
