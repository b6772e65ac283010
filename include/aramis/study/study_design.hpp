#pragma once
// A repeated-measures study as data (docs/study.md "Study files"): subjects, tasks, conditions (each with the
// program keys it sets: force-feedback level and amplification, snap mode, ...) and repetitions, and the
// seeded, counter-balanced schedule of its runs: condition orders from a Williams design (every condition at
// every position, and after every other condition, equally often), subjects assigned to its rows by a seeded
// shuffle, task orders rotated across subjects.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace aramis::study {

struct StudyCondition {
  std::string name;
  nlohmann::json program = nlohmann::json::object();  // program keys this condition sets (docs/formats/program.md)
};

// A group of subjects compared with the others (young, experienced, robot-experienced surgeons, ...).
struct StudyGroup {
  std::string name;
  std::vector<std::string> subjects;  // as the file lists them; each a subject of the study, in one group only
};

struct StudyDesign {
  std::string name;
  std::vector<std::string> subjects;
  std::vector<std::string> tasks;
  std::vector<StudyCondition> conditions;
  int repetitions = 1;
  std::vector<StudyGroup> groups;  // in file order; empty without "groups" (a subject in none is in no group)
};

// Reads a study file (schema aramis.study/1); ConfigError naming the file and the key.
StudyDesign loadStudy(const std::filesystem::path& file);

// Row `row` of a Williams design for k conditions: a permutation of 0..k-1. Rows 0..k-1 (k even) or 0..2k-1
// (k odd: the square and its mirror image) put every condition at every position once and every condition
// directly after every other once (twice for k odd).
std::vector<int> williamsRow(int k, int row);
int williamsRows(int k);

struct ScheduledRun {
  int run = 0;  // 1, 2, ... in the order the runs happen
  std::string subject, task, condition;
  int repetition = 1;
};

// Subject by subject in the study's order: for each of the subject's tasks (its rotation of the task list), each
// repetition, the conditions in the subject's Williams row (repetition r shifted by r - 1 rows, so blocks differ).
// The subjects' rows come from a shuffle seeded by `seed`: the same seed gives the same schedule.
std::vector<ScheduledRun> schedule(const StudyDesign& design, std::uint64_t seed);

// One run of the schedule as the console plays it: the condition's program keys (merged into the session's
// program file) and the tags of its recording {"study", "seed", "run", "subject", "task", "condition",
// "repetition"} (docs/study.md).
struct StudyRun {
  ScheduledRun run;
  std::string study;
  nlohmann::json program_patch = nlohmann::json::object();
  nlohmann::json tags = nlohmann::json::object();
  std::string sessionName() const { return study + " run " + std::to_string(run.run); }
};
StudyRun studyRun(const StudyDesign& design, std::uint64_t seed, const ScheduledRun& run);

}  // namespace aramis::study
