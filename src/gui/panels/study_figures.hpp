#pragma once
// The study panel's figures of a measures table (docs/study.md "The study panel"), one tab each with the choice
// of what it shows: "Box plot" (a measure by condition, BoxPlotWidget), "Force progression" (a task's runs over
// normalized time, ForceProgressionChart, from study::forceProgressions) and "Times per group" (a completion-time
// measure per subject group and condition, GroupBoxChart, from the study file's groups). The numbers come from
// the study layer, the same as `aramis-cli study report`'s figures; this widget only picks and draws them.
#include <QTabWidget>
#include <optional>
#include <vector>

#include "aramis/study/force_progression.hpp"
#include "aramis/study/measures.hpp"
#include "aramis/study/study_design.hpp"

class QComboBox;

namespace aramis::gui {

class BoxPlotWidget;
class ForceProgressionChart;
class GroupBoxChart;

class StudyFigures : public QTabWidget {
 public:
  explicit StudyFigures(QWidget* parent = nullptr);

  // The measures, the force progressions of their runs (study::forceProgressions) and, with a study loaded, its
  // groups (nullopt: no study). Each tab shows its first choice.
  void setTable(study::MeasureTable table, std::vector<study::ForceProgression> forces);
  void setGroups(std::optional<std::vector<study::StudyGroup>> groups);

  void showMeasure(std::size_t index);        // table measure `index` in the box plot
  void showTask(std::size_t index);           // the index-th task of the progressions
  void showTimesPerGroup(std::size_t index);  // the index-th completion-time measure

  BoxPlotWidget* boxPlot() const { return box_plot_; }
  ForceProgressionChart* forceChart() const { return force_chart_; }
  GroupBoxChart* groupChart() const { return group_chart_; }
  // The tasks of the progressions (in their order) and the table's completion-time measures (indices).
  const std::vector<std::string>& tasks() const { return tasks_; }
  const std::vector<std::size_t>& completionTimes() const { return times_; }

 private:
  QWidget* chartTab(QComboBox* choice, QWidget* chart);
  void fillChoices();
  void refreshGroups();

  study::MeasureTable table_;
  std::vector<study::ForceProgression> forces_;
  std::optional<std::vector<study::StudyGroup>> groups_;
  std::vector<std::string> tasks_;
  std::vector<std::size_t> times_;

  QComboBox* measure_box_ = nullptr;
  QComboBox* task_box_ = nullptr;
  QComboBox* times_box_ = nullptr;
  BoxPlotWidget* box_plot_ = nullptr;
  ForceProgressionChart* force_chart_ = nullptr;
  GroupBoxChart* group_chart_ = nullptr;
};

}  // namespace aramis::gui
