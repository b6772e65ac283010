#include "panels/box_plot_widget.hpp"

#include <QtCharts/QBoxPlotSeries>
#include <QtCharts/QChart>
#include <QtCharts/QScatterSeries>
#include <algorithm>
#include <cmath>

namespace aramis::gui {

namespace {

QtCharts::QScatterSeries* pointSeries(const QString& name, double size, const QBrush& brush, const QPen& pen) {
  auto* s = new QtCharts::QScatterSeries;
  s->setName(name);
  s->setMarkerShape(QtCharts::QScatterSeries::MarkerShapeCircle);
  s->setMarkerSize(size);
  s->setBrush(brush);
  s->setPen(pen);
  return s;
}

}  // namespace

BoxPlotWidget::BoxPlotWidget(QWidget* parent) : ChartWidget(parent) { clear(); }

double BoxPlotWidget::jitter(std::size_t k) { return 0.12 * (static_cast<double>(k % 5) / 2.0 - 1.0); }

void BoxPlotWidget::setMeasure(const QString& title, const std::vector<QString>& conditions,
                               const std::vector<std::vector<double>>& values) {
  points_.assign(conditions.size(), {});
  for (const std::vector<double>& subject : values)
    for (std::size_t c = 0; c < subject.size() && c < points_.size(); ++c)
      if (std::isfinite(subject[c])) points_[c].push_back(subject[c]);
  boxes_.clear();
  for (const std::vector<double>& p : points_) boxes_.push_back(p.empty() ? study::BoxStats{} : study::boxStats(p));
  computeFriedman(values, conditions.size());
  box_series_ = nullptr, points_series_ = outlier_series_ = nullptr;
  if (conditions.empty()) {
    reset(tr("no measures"));
    return;
  }
  reset(chartTitle(title, friedmanLine()));
  QStringList names;
  for (const QString& c : conditions) names << c;
  addCategoryAxis(names);
  const auto [lo, hi] = chartValueRange(points_);
  const double pad = 0.05 * (hi > lo ? hi - lo : 1.0);
  addValueAxis(measureAxisTitle(title), lo - pad, hi + pad, Qt::AlignLeft);
  addBoxes(conditions);
  addPoints();
}

void BoxPlotWidget::clear() { setMeasure({}, {}, {}); }

void BoxPlotWidget::addBoxes(const std::vector<QString>& conditions) {
  box_series_ = new QtCharts::QBoxPlotSeries;
  box_series_->setBoxWidth(0.5);
  for (std::size_t c = 0; c < conditions.size(); ++c) {
    // A condition without values keeps its place with an empty box, so the boxes stay under their names.
    QtCharts::QBoxSet* set = boxSet(boxes_[c], conditions[c], chartColor(c));
    if (boxes_[c].n == 0) set->setBrush(Qt::NoBrush), set->setPen(Qt::NoPen);
    box_series_->append(set);
  }
  addSeries(box_series_);
}

void BoxPlotWidget::addPoints() {
  points_series_ = pointSeries(tr("subjects"), 6.0, QColor(40, 40, 40), Qt::NoPen);
  outlier_series_ = pointSeries(tr("outliers"), 12.0, Qt::NoBrush, QPen(Qt::red, 1.5));
  for (std::size_t c = 0; c < points_.size(); ++c)
    for (std::size_t k = 0; k < points_[c].size(); ++k) {
      const double v = points_[c][k], x = static_cast<double>(c) + jitter(k);
      points_series_->append(x, v);
      if (v < boxes_[c].whisker_lo || v > boxes_[c].whisker_hi) outlier_series_->append(x, v);
    }
  addSeries(points_series_);
  addSeries(outlier_series_);
}

void BoxPlotWidget::computeFriedman(const std::vector<std::vector<double>>& values, std::size_t conditions) {
  friedman_.reset();
  if (conditions < 2 || values.empty()) return;
  for (const std::vector<double>& block : values)
    if (block.size() != conditions ||
        !std::all_of(block.begin(), block.end(), [](double v) { return std::isfinite(v); }))
      return;
  friedman_ = study::friedman(values);
}

QString BoxPlotWidget::friedmanLine() const {
  if (!friedman_) return {};
  return tr("Friedman χ²(%1) = %2, p = %3")
      .arg(friedman_->k - 1)
      .arg(QString::number(friedman_->statistic, 'g', 6), QString::number(friedman_->p, 'g', 6));
}

}  // namespace aramis::gui
