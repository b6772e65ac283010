// Study files and their schedules (docs/study.md "Study files"): the Williams design balances positions and
// first-order carry-over, every subject gets every task, condition and repetition exactly once, the seed
// decides the assignment and nothing else, and malformed study files are refused naming the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "aramis/model/config_error.hpp"
#include "aramis/study/study_design.hpp"
#include "cli_runner.hpp"
#include "study_temp_dir.hpp"

namespace aramis::study {
namespace {

namespace fs = std::filesystem;

TEST(StudyDesign, WilliamsRowsBalancePositionsAndCarryOver) {
  for (int k = 2; k <= 7; ++k) {
    const int rows = williamsRows(k);
    std::map<std::pair<int, int>, int> at;     // (condition, position) -> rows
    std::map<std::pair<int, int>, int> after;  // (previous, next) -> rows
    for (int r = 0; r < rows; ++r) {
      const std::vector<int> row = williamsRow(k, r);
      ASSERT_EQ(std::set<int>(row.begin(), row.end()).size(), static_cast<std::size_t>(k)) << "a permutation";
      for (int i = 0; i < k; ++i) ++at[{row[static_cast<std::size_t>(i)], i}];
      for (int i = 1; i < k; ++i) ++after[{row[static_cast<std::size_t>(i - 1)], row[static_cast<std::size_t>(i)]}];
    }
    for (int c = 0; c < k; ++c) {
      for (int i = 0; i < k; ++i) {
        EXPECT_EQ((at[{c, i}]), rows / k) << "k " << k << " condition " << c << " at " << i;
      }
    }
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) {
        if (a != b) {
          EXPECT_EQ((after[{a, b}]), rows / k) << "k " << k << ": " << b << " after " << a;
        }
      }
  }
}

StudyDesign design(int subjects, int tasks, int conditions, int repetitions) {
  StudyDesign d;
  d.name = "t";
  for (int i = 0; i < subjects; ++i) d.subjects.push_back("s" + std::to_string(i + 1));
  for (int i = 0; i < tasks; ++i) d.tasks.push_back("task" + std::to_string(i + 1));
  for (int i = 0; i < conditions; ++i) d.conditions.push_back({"c" + std::to_string(i + 1), {}});
  d.repetitions = repetitions;
  return d;
}

TEST(StudyDesign, EverySubjectGetsEveryRunOnceAndPositionsAreBalanced) {
  for (const auto& [subjects, tasks, conditions, reps] :
       std::vector<std::tuple<int, int, int, int>>{{6, 2, 3, 1}, {8, 1, 4, 2}, {5, 3, 2, 3}, {12, 2, 3, 2}}) {
    const StudyDesign d = design(subjects, tasks, conditions, reps);
    const std::vector<ScheduledRun> runs = schedule(d, 42);
    ASSERT_EQ(runs.size(), static_cast<std::size_t>(subjects * tasks * conditions * reps));
    std::set<std::tuple<std::string, std::string, std::string, int>> seen;
    std::map<std::pair<std::string, int>, int> first_block_position;  // (condition, position) over subjects
    for (std::size_t i = 0; i < runs.size(); ++i) {
      EXPECT_EQ(runs[i].run, static_cast<int>(i) + 1);
      EXPECT_TRUE(seen.insert({runs[i].subject, runs[i].task, runs[i].condition, runs[i].repetition}).second)
          << "run " << runs[i].run << " twice";
    }
    // The first block (task, repetition 1) of each subject: over a whole number of Williams rows every
    // condition comes at every position equally often.
    const int rows = williamsRows(conditions);
    if (subjects % rows == 0) {
      for (std::size_t s = 0; s < d.subjects.size(); ++s) {
        const std::size_t begin = s * static_cast<std::size_t>(tasks * conditions * reps);
        for (int i = 0; i < conditions; ++i) ++first_block_position[{runs[begin + i].condition, i}];
      }
      for (const auto& c : d.conditions)
        for (int i = 0; i < conditions; ++i)
          EXPECT_EQ((first_block_position[{c.name, i}]), subjects / conditions) << c.name << " at " << i;
    }
    // The same seed, the same schedule; another seed, another assignment (for some seed of ten).
    const std::vector<ScheduledRun> again = schedule(d, 42);
    for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(again[i].condition, runs[i].condition);
    bool differs = false;
    for (std::uint64_t seed = 1; seed <= 10 && !differs; ++seed) {
      const std::vector<ScheduledRun> other = schedule(d, seed);
      for (std::size_t i = 0; i < runs.size(); ++i) differs = differs || other[i].condition != runs[i].condition;
    }
    EXPECT_TRUE(differs) << "the seed has no effect";
  }
}

class StudyFiles : public StudyTempDir {
 protected:
  fs::path write(const std::string& text) const { return StudyTempDir::write("study.json", text); }
};

TEST_F(StudyFiles, TheShippedStudyLoadsAndMalformedOnesAreRefusedNamingTheKey) {
  const StudyDesign shipped =
      loadStudy(fs::path(ARAMIS_TEST_DATA_DIR) / ".." / ".." / "models" / "studies" / "force-feedback.json");
  EXPECT_EQ(shipped.subjects.size(), 6U);
  EXPECT_EQ(shipped.conditions.size(), 3U);
  EXPECT_EQ(shipped.conditions[2].program.at("force_feedback").at("amplification"), 2.0);
  const std::string head = R"({"schema": "aramis.study/1", "name": "x", "tasks": ["knot"], )";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + R"("subjects": ["a", "a"], "conditions": [{"name": "c1"}, {"name": "c2"}]})", "'a' is named twice"},
      {head + R"("subjects": ["a,b"], "conditions": [{"name": "c1"}, {"name": "c2"}]})", "subjects[0]"},
      {head + R"("subjects": {"count": 0}, "conditions": [{"name": "c1"}, {"name": "c2"}]})", "count"},
      {head + R"("subjects": ["a"], "conditions": [{"name": "c1"}]})", "at least 2 conditions"},
      {head + R"("subjects": ["a"], "conditions": [{"name": "c1"}, {"name": "c1"}]})", "'c1' is named twice"},
      {head + R"("subjects": ["a"], "conditions": [{"name": "c1"}, {"name": "c2", "programme": {}}]})",
       "unknown key 'programme'"},
      {head + R"("subjects": ["a"], "conditions": [{"name": "c1"}, {"name": "c2"}], "repetitions": 0})", "repetitions"},
      {head + R"("subjects": ["a"], "conditions": [{"name": "c1"}, {"name": "c2"}], "seed": 3})", "unknown key 'seed'"},
      {head + R"("subjects": {"count": 10000}, "conditions": [{"name": "c1"}, {"name": "c2"}], "repetitions": 100})",
       "2000000 runs, more than 1000000"},
  };
  for (const auto& [text, needle] : cases) {
    try {
      (void)loadStudy(write(text));
      ADD_FAILURE() << "accepted: " << text;
    } catch (const model::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("study.json"), std::string::npos) << e.what();
    }
  }
}

// "groups": subject lists by group name, kept in the file's order (not the sorted order a JSON object has), each
// subject of the study in one group at most; a subject in none is in no group.
TEST_F(StudyFiles, GroupsKeepTheFileOrderAndBadOnesAreRefusedNamingThem) {
  const std::string head = R"({"schema": "aramis.study/1", "name": "x", "tasks": ["knot"],
      "subjects": ["s1", "s2", "s3", "s4", "s5"], "conditions": [{"name": "c1"}, {"name": "c2"}], )";
  const StudyDesign d = loadStudy(write(head + R"("groups": {"young": ["s3", "s1"], "expert": ["s2"],
      "robotic": ["s4"]}})"));
  ASSERT_EQ(d.groups.size(), 3U);
  EXPECT_EQ(d.groups[0].name, "young");
  EXPECT_EQ(d.groups[0].subjects, (std::vector<std::string>{"s3", "s1"}));
  EXPECT_EQ(d.groups[1].name, "expert");
  EXPECT_EQ(d.groups[2].name, "robotic");
  EXPECT_EQ(d.groups[2].subjects, std::vector<std::string>{"s4"});
  EXPECT_TRUE(loadStudy(write(head + R"("repetitions": 1})")).groups.empty());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"("groups": {"a": ["s1", "s9"]}})", "'s9' is not a subject of the study"},
      {R"("groups": {"a": ["s1"], "b": ["s2", "s1"]}})", "'s1' is in group 'a' already"},
      {R"("groups": {"a": ["s1", "s1"]}})", "'s1' is named twice"},
      {R"("groups": {"a,b": ["s1"]}})", "'a,b': a group's name is"},
      {R"("groups": {" a": ["s1"]}})", "a group's name is"},
      {R"("groups": {"a": []}})", "needs at least 1 subjects"},
      {R"("groups": {"a": "s1"}})", "groups.a"},
      {R"("groups": {"a": [1]}})", "expected a name string"},
      {R"("groups": {"a": [null, "s1"]}})", "expected a name string"},
      {R"("groups": {"a": {"s1": true}}})", "expected an array of subjects"},
      {R"("groups": ["s1", "s2"]})", "expected an object of subject lists"},
      {R"("groups": {}})", "expected an object of subject lists"},
      {R"("groups": 3})", "groups"},
  };
  for (const auto& [tail, needle] : cases) {
    try {
      (void)loadStudy(write(head + tail));
      ADD_FAILURE() << "accepted: " << tail;
    } catch (const model::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("study.json"), std::string::npos) << e.what();
    }
  }
  // Through the CLI: exit 2 naming the subject.
  const fs::path bad = write(head + R"("groups": {"a": ["s1", "nobody"]}})");
  EXPECT_EQ(
      test::runCli("study schedule --study " + bad.string() + " --seed 1 --out " + (dir_ / "s.csv").string()).code, 2);
  EXPECT_NE(test::cliStderr().find("'nobody' is not a subject of the study"), std::string::npos) << test::cliStderr();
}

TEST_F(StudyFiles, TheCommandWritesTheScheduleAndRefusesBadInput) {
  const fs::path out = dir_ / "schedule.csv";
  const std::string study =
      (fs::path(ARAMIS_TEST_DATA_DIR) / ".." / ".." / "models" / "studies" / "force-feedback.json").string();
  const auto r = test::runCli("study schedule --study " + study + " --seed 7 --out " + out.string());
  ASSERT_EQ(r.code, 0) << test::cliStderr();
  EXPECT_NE(r.out.find("\"runs\":36"), std::string::npos) << r.out;  // 6 subjects x 2 tasks x 3 conditions
  std::ifstream in(out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("# aramis study 'force-feedback' schedule, seed 7", 0), 0U) << line;
  std::getline(in, line);
  EXPECT_EQ(line, "run,subject,task,condition,repetition");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 36);
  const fs::path bad = write(R"({"schema": "aramis.study/1", "name": "x"})");
  EXPECT_EQ(test::runCli("study schedule --study " + bad.string() + " --seed 7 --out " + out.string()).code, 2);
  EXPECT_EQ(test::runCli("study schedule --study " + study + " --seed -1 --out " + out.string()).code, 2);
}

}  // namespace
}  // namespace aramis::study
