#pragma once
// A box plot of one study measure by condition (thesis fig. 4.2, 4.3) as a QtCharts figure (ChartWidget), from
// the study layer's box statistics (study::boxStats: Tukey boxes, quartiles of numpy's default): a QBoxPlotSeries
// with one QBoxSet per condition in order (lower whisker, q1, median, q3, upper whisker), every subject's value
// as a point of a QScatterSeries beside its box, the outliers ringed in red by a second one, the value axis
// titled with the measure and its unit, and the Friedman test over the conditions under the title.
#include <QString>
#include <optional>
#include <vector>

#include "aramis/study/box_plot.hpp"
#include "aramis/study/statistics.hpp"
#include "panels/chart_widget.hpp"

namespace QtCharts {
class QBoxPlotSeries;
class QScatterSeries;
}  // namespace QtCharts

namespace aramis::gui {

class BoxPlotWidget : public ChartWidget {
 public:
  explicit BoxPlotWidget(QWidget* parent = nullptr);

  // values[subject][condition] of one measure (study::Measure), the conditions' names in order. Non-finite
  // values are left out; the Friedman line needs every subject complete and two conditions.
  void setMeasure(const QString& title, const std::vector<QString>& conditions,
                  const std::vector<std::vector<double>>& values);
  void clear();
  const std::vector<study::BoxStats>& boxes() const { return boxes_; }
  const std::optional<study::FriedmanResult>& friedman() const { return friedman_; }

  // The chart's series (null while cleared).
  QtCharts::QBoxPlotSeries* boxSeries() const { return box_series_; }
  QtCharts::QScatterSeries* subjectPoints() const { return points_series_; }
  QtCharts::QScatterSeries* outlierPoints() const { return outlier_series_; }

  // Where the k-th subject's point of a condition stands beside the box's centre (in categories): a fixed
  // spread of five places, so a figure is reproducible.
  static double jitter(std::size_t k);

 private:
  void addBoxes(const std::vector<QString>& conditions);
  void addPoints();
  void computeFriedman(const std::vector<std::vector<double>>& values, std::size_t conditions);
  QString friedmanLine() const;

  std::vector<std::vector<double>> points_;  // per condition
  std::vector<study::BoxStats> boxes_;
  std::optional<study::FriedmanResult> friedman_;
  QtCharts::QBoxPlotSeries* box_series_ = nullptr;
  QtCharts::QScatterSeries* points_series_ = nullptr;
  QtCharts::QScatterSeries* outlier_series_ = nullptr;
};

}  // namespace aramis::gui
