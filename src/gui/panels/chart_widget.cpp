#include "panels/chart_widget.hpp"

#include <QGraphicsLayout>
#include <QtCharts/QAbstractAxis>
#include <QtCharts/QAbstractSeries>
#include <QtCharts/QBarCategoryAxis>
#include <QtCharts/QBoxSet>
#include <QtCharts/QChart>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <vector>

#include "panels/plot_widget.hpp"

namespace aramis::gui {

ChartWidget::ChartWidget(QWidget* parent) : QtCharts::QChartView(parent) {
  setMinimumSize(240, 160);
  setRenderHint(QPainter::Antialiasing);
  chart()->setAnimationOptions(QtCharts::QChart::NoAnimation);
  chart()->legend()->hide();
  chart()->layout()->setContentsMargins(0, 0, 0, 0);
}

void ChartWidget::reset(const QString& title) {
  chart()->removeAllSeries();
  for (QtCharts::QAbstractAxis* axis : chart()->axes()) {
    chart()->removeAxis(axis);
    delete axis;
  }
  chart()->setTitle(title);
}

QtCharts::QValueAxis* ChartWidget::addValueAxis(const QString& title, double lo, double hi, Qt::Alignment side,
                                                int count) {
  if (!(hi > lo)) hi = lo + 1.0;
  std::vector<double> ticks = study::axisTicks(lo, hi, count);
  if (ticks.size() < 2) ticks = {lo, hi};
  auto* axis = new QtCharts::QValueAxis;
  axis->setRange(ticks.front(), ticks.back());
  axis->setTickCount(static_cast<int>(ticks.size()));
  axis->setLabelFormat(QStringLiteral("%g"));
  axis->setTitleText(title);
  chart()->addAxis(axis, side);
  return axis;
}

QtCharts::QBarCategoryAxis* ChartWidget::addCategoryAxis(const QStringList& categories) {
  auto* axis = new QtCharts::QBarCategoryAxis;
  axis->append(categories);
  chart()->addAxis(axis, Qt::AlignBottom);
  return axis;
}

void ChartWidget::addSeries(QtCharts::QAbstractSeries* series) {
  chart()->addSeries(series);
  for (QtCharts::QAbstractAxis* axis : chart()->axes()) series->attachAxis(axis);
}

QColor chartColor(std::size_t i) { return trackColor(static_cast<int>(i % 4) + 1); }

QtCharts::QBoxSet* boxSet(const study::BoxStats& b, const QString& label, const QColor& colour) {
  auto* set = new QtCharts::QBoxSet(b.whisker_lo, b.q1, b.median, b.q3, b.whisker_hi, label);
  set->setBrush(colour.lighter(160));
  set->setPen(QPen(colour.darker(160), 1.5));
  return set;
}

QString measureAxisTitle(const QString& measure) {
  const std::string unit = study::measureUnit(measure.toStdString());
  return unit.empty() ? measure : measure + " [" + QString::fromStdString(unit) + "]";
}

std::pair<double, double> chartValueRange(const std::vector<std::vector<double>>& values) {
  double lo = 0.0, hi = 1.0;
  bool first = true;
  for (const std::vector<double>& p : values)
    for (double v : p) {
      lo = first ? v : std::min(lo, v), hi = first ? v : std::max(hi, v);
      first = false;
    }
  return {lo, hi};
}

QString chartTitle(const QString& name, const QString& detail) {
  QString title = QStringLiteral("<b>%1</b>").arg(name.toHtmlEscaped());
  if (!detail.isEmpty()) title += QStringLiteral("<br><small>%1</small>").arg(detail.toHtmlEscaped());
  return title;
}

}  // namespace aramis::gui
