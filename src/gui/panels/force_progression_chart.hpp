#pragma once
// The force progression of a study's runs by condition (thesis fig. 2.8) as a QtCharts figure (ChartWidget): per
// condition the mean force over normalized time (0 = the start of the operating phase, 1 = its end) as a line,
// with a band between a low and a high curve (e.g. quartiles or mean +- sd over the subjects) in the same colour,
// the conditions named in the legend. The curves come from the study layer; the chart only draws them.
#include <QString>
#include <string>
#include <vector>

#include "panels/chart_widget.hpp"

namespace QtCharts {
class QAreaSeries;
class QLineSeries;
}  // namespace QtCharts

namespace aramis::gui {

// One condition's curve: every vector of the same length, t ascending within 0..1, low <= mean <= high not
// required (the band is what the caller computed), forces in N.
struct ForceCurve {
  std::string condition;
  std::vector<double> t, mean, low, high;
};

class ForceProgressionChart : public ChartWidget {
 public:
  explicit ForceProgressionChart(QWidget* parent = nullptr);

  // std::invalid_argument naming the condition on vectors of unequal length, t outside 0..1 or not ascending,
  // or a non-finite value; the chart is then left as it was.
  void setCurves(const QString& title, const std::vector<ForceCurve>& curves);
  void clear();

  std::size_t curveCount() const { return lines_.size(); }
  // Curve i's mean line and its band (upper series: high, lower series: low).
  QtCharts::QLineSeries* meanLine(std::size_t i) const { return lines_.at(i); }
  QtCharts::QAreaSeries* band(std::size_t i) const { return bands_.at(i); }

 private:
  void addCurve(const ForceCurve& curve, const QColor& colour);

  std::vector<QtCharts::QLineSeries*> lines_;
  std::vector<QtCharts::QAreaSeries*> bands_;
};

// The checks of setCurves on one curve (std::invalid_argument naming the condition).
void checkForceCurve(const ForceCurve& curve);

}  // namespace aramis::gui
