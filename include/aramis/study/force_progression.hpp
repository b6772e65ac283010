#pragma once
// Force progressions over time (thesis fig. 2.8; docs/study.md "Report", "Force progressions"): per task,
// condition and instrument track, the force magnitude |f| of a study's recorded runs over normalised time (0 at a
// run's first sample, 1 at its last, over every track), each run's force held from sample to sample as
// mean_force does, averaged over the condition's runs with the band of their minimum and maximum.
// Plain data, so that the report draws it as SVG and the GUI can draw the same numbers with QtCharts.
#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include "aramis/storage/store.hpp"
#include "aramis/study/measures.hpp"

namespace aramis::study {

// Which runs count: those of `tasks` (a task "" is a session without a task tag) whose subject is one of that
// task's subjects and whose condition is one of `conditions`.
struct RunSelection {
  struct Task {
    std::string name;
    std::set<std::string> subjects;
  };
  std::vector<Task> tasks;              // figure order
  std::vector<std::string> conditions;  // curve order
};
// The runs behind a MeasureTable: per completion-time measure (`completion_time_s`: task "", `TASK.completion_time_s`:
// TASK) in table order, its subjects; the table's conditions.
RunSelection runSelection(const MeasureTable& table);

// One track's force magnitude over one run: t[i] in s since the run's first sample, force[i] = |f| in N.
struct ForceTrack {
  int track = 0;
  std::vector<double> t, force;
};
struct ForceRun {
  storage::Id session = 0;
  std::string subject, condition, task;
  double duration = 0.0;           // s: the last sample's time minus the first's, over every track
  std::vector<ForceTrack> tracks;  // ascending; only tracks with a non-zero force in some sample
};

// The stored sessions the selection takes (tags "subject", "condition" and, where the selection has a task other
// than "", "task"; sessions without samples left out), in session order.
std::vector<ForceRun> loadForceRuns(storage::Store& store, const RunSelection& selection);

// The mean curve of one task, condition and track over `runs` runs, at u[i] = i / (points - 1).
struct ForceProgression {
  std::string task, condition;
  int track = 0;
  std::size_t runs = 0;
  std::vector<double> u, mean, min, max;  // |f| in N at normalised time u
};

// Task by task (selection order), condition by condition (selection order), track by track (ascending); a
// condition or track without runs gives no progression. Run r's value at u is the force of its last sample at or
// before u * duration (before its first sample: the first sample's). points 2 .. 100000.
std::vector<ForceProgression> forceProgressions(const std::vector<ForceRun>& runs, const RunSelection& selection,
                                                int points = 200);
// loadForceRuns then forceProgressions.
std::vector<ForceProgression> forceProgressions(storage::Store& store, const MeasureTable& table, int points = 200);

}  // namespace aramis::study
