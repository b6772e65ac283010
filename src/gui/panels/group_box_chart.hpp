#pragma once
// Performance times per group of subjects (docs/study.md "Report", "Groups") as a QtCharts figure (ChartWidget):
// for one completion-time measure the study layer's cells (study::groupCells: per group of the study file and
// condition, that group's subjects' values), one QBoxPlotSeries per group named in the legend with one QBoxSet
// per condition from study::boxStats (the conditions on the category axis, the groups' boxes side by side within
// each), the value axis titled with the measure and its unit.
#include <QString>
#include <vector>

#include "aramis/study/group_plot.hpp"
#include "panels/chart_widget.hpp"

namespace QtCharts {
class QBoxPlotSeries;
}  // namespace QtCharts

namespace aramis::gui {

class GroupBoxChart : public ChartWidget {
 public:
  explicit GroupBoxChart(QWidget* parent = nullptr);

  // A cell without values keeps its place with an empty box, so the boxes stay under their conditions.
  void setGroups(const study::GroupPlotInput& in);
  // No boxes; `why` (e.g. "the study file has no groups") as the title.
  void clear(const QString& why);

  // study::groupCells of the last setGroups (group by group, condition by condition) and their boxes.
  const std::vector<study::GroupCell>& cells() const { return cells_; }
  const std::vector<study::BoxStats>& boxes() const { return boxes_; }
  std::size_t groupCount() const { return series_.size(); }
  QtCharts::QBoxPlotSeries* groupSeries(std::size_t g) const { return series_.at(g); }

 private:
  void addGroup(const study::StudyGroup& group, std::size_t g, const std::vector<std::string>& conditions);

  std::vector<study::GroupCell> cells_;
  std::vector<study::BoxStats> boxes_;
  std::vector<QtCharts::QBoxPlotSeries*> series_;
};

}  // namespace aramis::gui
