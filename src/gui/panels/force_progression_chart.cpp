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

QtCharts::QLineSeries* curveLine(const std::vector<double>& u, const std::vector<double>& y, QObject* parent) {
  auto* line = new QtCharts::QLineSeries(parent);
  for (std::size_t i = 0; i < u.size(); ++i) line->append(u[i], y[i]);
  return line;
}

// The lowest and highest force of the bands and means ({0, 1} without curves).
std::pair<double, double> forceExtent(const std::vector<study::ForceProgression>& progressions) {
  std::vector<std::vector<double>> values;
  for (const study::ForceProgression& p : progressions) values.insert(values.end(), {p.mean, p.min, p.max});
  return chartValueRange(values);
}

// Where progression i's `of` (its condition or track) first appears among the progressions': its colour or dash.
template <class Of>
std::size_t rankOf(const std::vector<study::ForceProgression>& progressions, std::size_t i, Of of) {
  std::vector<decltype(of(progressions[i]))> seen;
  for (const study::ForceProgression& p : progressions)
    if (std::find(seen.begin(), seen.end(), of(p)) == seen.end()) seen.push_back(of(p));
  return static_cast<std::size_t>(std::find(seen.begin(), seen.end(), of(progressions[i])) - seen.begin());
}

std::size_t trackCount(const std::vector<study::ForceProgression>& progressions) {
  std::vector<int> tracks;
  tracks.reserve(progressions.size());
  for (const study::ForceProgression& p : progressions) tracks.push_back(p.track);
  std::sort(tracks.begin(), tracks.end());
  return static_cast<std::size_t>(std::unique(tracks.begin(), tracks.end()) - tracks.begin());
}

}  // namespace

void checkForceProgression(const study::ForceProgression& p) {
  const std::string what = "force progression of condition '" + p.condition + "': ";
  const std::size_t n = p.u.size();
  if (p.mean.size() != n || p.min.size() != n || p.max.size() != n)
    throw std::invalid_argument(what + "u, mean, min and max differ in length");
  if (!finiteValues(p.u) || !finiteValues(p.mean) || !finiteValues(p.min) || !finiteValues(p.max))
    throw std::invalid_argument(what + "a value is not a finite number");
  for (std::size_t i = 0; i < n; ++i)
    if (p.u[i] < 0.0 || p.u[i] > 1.0 || (i > 0 && !(p.u[i] > p.u[i - 1])))
      throw std::invalid_argument(what + "u must ascend within 0..1");
}

ForceProgressionChart::ForceProgressionChart(QWidget* parent) : ChartWidget(parent) {
  chart()->legend()->setAlignment(Qt::AlignBottom);
  clear();
}

void ForceProgressionChart::setProgressions(const QString& title,
                                            const std::vector<study::ForceProgression>& progressions) {
  for (const study::ForceProgression& p : progressions) checkForceProgression(p);
  lines_.clear(), bands_.clear();
  reset(progressions.empty() ? tr("no force progression") : chartTitle(title));
  chart()->legend()->setVisible(!progressions.empty());
  if (progressions.empty()) return;
  addValueAxis(tr("normalized time"), 0.0, 1.0, Qt::AlignBottom);
  const auto [lo, hi] = forceExtent(progressions);
  addValueAxis(tr("force [N]"), lo, hi, Qt::AlignLeft);
  addCurves(progressions);
}

// Colour by condition, dash by track (named only when there are several).
void ForceProgressionChart::addCurves(const std::vector<study::ForceProgression>& progressions) {
  static const Qt::PenStyle kDashes[] = {Qt::SolidLine, Qt::DashLine, Qt::DotLine, Qt::DashDotLine};
  const bool tracks = trackCount(progressions) > 1;
  for (std::size_t i = 0; i < progressions.size(); ++i) {
    const study::ForceProgression& p = progressions[i];
    const QColor colour = chartColor(rankOf(progressions, i, [](const auto& c) { return c.condition; }));
    const std::size_t dash = rankOf(progressions, i, [](const auto& c) { return c.track; }) % 4;
    const QString name = QString::fromStdString(p.condition) + (tracks ? tr(", track %1").arg(p.track) : QString());
    addCurve(p, name, QPen(colour, 2.0, kDashes[dash]));
  }
}

void ForceProgressionChart::clear() { setProgressions({}, {}); }

void ForceProgressionChart::addCurve(const study::ForceProgression& p, const QString& name, const QPen& pen) {
  auto* band = new QtCharts::QAreaSeries;
  band->setUpperSeries(curveLine(p.u, p.max, band));  // the band owns its bounds
  band->setLowerSeries(curveLine(p.u, p.min, band));
  band->setName(name + tr(" band"));
  QColor fill = pen.color();
  fill.setAlpha(60);
  band->setBrush(fill);
  band->setPen(Qt::NoPen);
  addSeries(band);
  for (QtCharts::QLegendMarker* m : chart()->legend()->markers(band)) m->setVisible(false);
  QtCharts::QLineSeries* mean = curveLine(p.u, p.mean, nullptr);
  mean->setName(name);
  mean->setPen(pen);
  addSeries(mean);
  bands_.push_back(band);
  lines_.push_back(mean);
}

}  // namespace aramis::gui
