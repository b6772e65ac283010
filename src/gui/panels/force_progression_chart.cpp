#include "panels/force_progression_chart.hpp"

#include <QtCharts/QAreaSeries>
#include <QtCharts/QChart>
#include <QtCharts/QLegend>
#include <QtCharts/QLegendMarker>
#include <QtCharts/QLineSeries>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aramis::gui {

namespace {

bool finiteValues(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

QtCharts::QLineSeries* curveLine(const std::vector<double>& t, const std::vector<double>& y, QObject* parent) {
  auto* line = new QtCharts::QLineSeries(parent);
  for (std::size_t i = 0; i < t.size(); ++i) line->append(t[i], y[i]);
  return line;
}

// The lowest and highest force of the bands and means ({0, 1} without curves).
std::pair<double, double> forceExtent(const std::vector<ForceCurve>& curves) {
  double lo = 0.0, hi = 1.0;
  bool first = true;
  for (const ForceCurve& c : curves)
    for (const std::vector<double>* v : {&c.mean, &c.low, &c.high})
      for (double f : *v) {
        lo = first ? f : std::min(lo, f), hi = first ? f : std::max(hi, f);
        first = false;
      }
  return {lo, hi};
}

}  // namespace

void checkForceCurve(const ForceCurve& c) {
  const std::string what = "force progression of condition '" + c.condition + "': ";
  const std::size_t n = c.t.size();
  if (c.mean.size() != n || c.low.size() != n || c.high.size() != n)
    throw std::invalid_argument(what + "t, mean, low and high differ in length");
  if (!finiteValues(c.t) || !finiteValues(c.mean) || !finiteValues(c.low) || !finiteValues(c.high))
    throw std::invalid_argument(what + "a value is not a finite number");
  for (std::size_t i = 0; i < n; ++i)
    if (c.t[i] < 0.0 || c.t[i] > 1.0 || (i > 0 && !(c.t[i] > c.t[i - 1])))
      throw std::invalid_argument(what + "t must ascend within 0..1");
}

ForceProgressionChart::ForceProgressionChart(QWidget* parent) : ChartWidget(parent) {
  chart()->legend()->setAlignment(Qt::AlignBottom);
  clear();
}

void ForceProgressionChart::setCurves(const QString& title, const std::vector<ForceCurve>& curves) {
  for (const ForceCurve& c : curves) checkForceCurve(c);
  lines_.clear(), bands_.clear();
  reset(curves.empty() ? tr("no force progression") : chartTitle(title));
  chart()->legend()->setVisible(!curves.empty());
  if (curves.empty()) return;
  addValueAxis(tr("normalized time"), 0.0, 1.0, Qt::AlignBottom);
  const auto [lo, hi] = forceExtent(curves);
  addValueAxis(tr("force [N]"), lo, hi, Qt::AlignLeft);
  for (std::size_t i = 0; i < curves.size(); ++i) addCurve(curves[i], chartColor(i));
}

void ForceProgressionChart::clear() { setCurves({}, {}); }

void ForceProgressionChart::addCurve(const ForceCurve& curve, const QColor& colour) {
  auto* band = new QtCharts::QAreaSeries;
  band->setUpperSeries(curveLine(curve.t, curve.high, band));  // the band owns its bounds
  band->setLowerSeries(curveLine(curve.t, curve.low, band));
  band->setName(QString::fromStdString(curve.condition) + tr(" band"));
  QColor fill = colour;
  fill.setAlpha(60);
  band->setBrush(fill);
  band->setPen(Qt::NoPen);
  addSeries(band);
  for (QtCharts::QLegendMarker* m : chart()->legend()->markers(band)) m->setVisible(false);
  QtCharts::QLineSeries* mean = curveLine(curve.t, curve.mean, nullptr);
  mean->setName(QString::fromStdString(curve.condition));
  mean->setPen(QPen(colour, 2.0));
  addSeries(mean);
  bands_.push_back(band);
  lines_.push_back(mean);
}

}  // namespace aramis::gui
