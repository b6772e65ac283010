#pragma once
// Performance times per group of subjects (docs/study.md "Report", "Groups"): for a completion-time measure, per
// group of the study file and per condition the box of that group's subjects' values, as SVG (conditions left to
// right, the groups' boxes side by side within each, a legend) and as the CSV of the numbers plotted.
// Headless, no dependency beyond the standard library.
#include <cstddef>
#include <string>
#include <vector>

#include "aramis/study/measures.hpp"
#include "aramis/study/study_design.hpp"

namespace aramis::study {

// Whether a measure is a run's completion time: `completion_time_s` or `TASK.completion_time_s`.
bool isCompletionTime(const std::string& measure);

// Every subject and condition of the table must be one of the study's: io::CsvError naming the first that is
// not, `measures_file` and `study_file`. (A subject in no group is fine: it is in no group's boxes.)
void checkTableOfStudy(const MeasureTable& table, const StudyDesign& design, const std::string& measures_file,
                       const std::string& study_file);

struct GroupPlotInput {
  const Measure* measure = nullptr;
  std::vector<std::string> conditions;  // column j of measure->values
  std::vector<StudyGroup> groups;       // in file order
};

// One group's values under one condition: its subjects' values, in the measure's subject order.
struct GroupCell {
  std::string group, condition;
  std::vector<std::string> subjects;
  std::vector<double> values;  // empty when none of the group's subjects has the measure
  double mean() const;         // 0 when empty
};
// Group by group (file order), within each condition by condition (table order).
std::vector<GroupCell> groupCells(const GroupPlotInput& in);

// `group,condition,n,mean,min,q1,median,q3,max,whisker_lo,whisker_hi,outliers`, one row per groupCells entry; a
// cell without values has n 0 and the other cells empty.
std::string groupPlotCsv(const GroupPlotInput& in);
// The plot: one <g class="box" data-group="..." data-condition="..."> per cell with values (its q1..q3 box in the
// group's colour, each subject's value as a dot), a legend of the groups, the value axis labelled with the
// measure and its unit.
std::string groupPlotSvg(const GroupPlotInput& in);

}  // namespace aramis::study
