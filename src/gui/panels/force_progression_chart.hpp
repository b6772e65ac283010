#pragma once
// The force progression of a study's runs (thesis fig. 2.8) as a QtCharts figure (ChartWidget): per condition and
// track the mean force |f| over normalized time (0 at a run's first sample, 1 at its last) as a line, with a band
// from the runs' minimum to their maximum in the same colour, the conditions named in the legend (and the tracks,
// dashed in turn, when there are several). The curves are the study layer's (study::forceProgressions, the
// numbers of the report's figure); the chart only draws them.
#include <QString>
#include <vector>

#include "aramis/study/force_progression.hpp"
#include "panels/chart_widget.hpp"

namespace QtCharts {
class QAreaSeries;
class QLineSeries;
}  // namespace QtCharts

namespace aramis::gui {

class ForceProgressionChart : public ChartWidget {
 public:
  explicit ForceProgressionChart(QWidget* parent = nullptr);

  // Usually one task's progressions. std::invalid_argument naming the condition on vectors of unequal length, u
  // outside 0..1 or not ascending, or a non-finite value; the chart is then left as it was.
  void setProgressions(const QString& title, const std::vector<study::ForceProgression>& progressions);
  void clear();

  std::size_t curveCount() const { return lines_.size(); }
  // Curve i's mean line and its band (upper series: max, lower series: min).
  QtCharts::QLineSeries* meanLine(std::size_t i) const { return lines_.at(i); }
  QtCharts::QAreaSeries* band(std::size_t i) const { return bands_.at(i); }

 private:
  void addCurves(const std::vector<study::ForceProgression>& progressions);
  void addCurve(const study::ForceProgression& p, const QString& name, const QPen& pen);

  std::vector<QtCharts::QLineSeries*> lines_;
  std::vector<QtCharts::QAreaSeries*> bands_;
};

// The checks of setProgressions on one progression (std::invalid_argument naming the condition).
void checkForceProgression(const study::ForceProgression& p);

}  // namespace aramis::gui
