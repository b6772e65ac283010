#pragma once
// The frame of the study figures drawn with QtCharts (docs/gui-panels.md "Charts"): a QChartView that every
// figure shares (no animation, so a chart is complete as soon as it is set; antialiased; the legend hidden
// unless a figure shows one) and the pieces the figures are built from: a value axis over the ticks of
// study::axisTicks, a category axis, the colour of the i-th condition and a QBoxSet from study::BoxStats.
// BoxPlotWidget (one measure by condition), ForceProgressionChart (force over normalized time, a line and a band
// per condition) and GroupBoxChart (one QBoxPlotSeries of boxSet()s per subject group over one category axis)
// derive from it.
#include <QColor>
#include <QString>
#include <QStringList>
#include <QtCharts/QChartView>
#include <utility>
#include <vector>

#include "aramis/study/box_plot.hpp"

namespace QtCharts {
class QAbstractSeries;
class QBarCategoryAxis;
class QBoxSet;
class QValueAxis;
}  // namespace QtCharts

namespace aramis::gui {

class ChartWidget : public QtCharts::QChartView {
 public:
  explicit ChartWidget(QWidget* parent = nullptr);

  QSize sizeHint() const override { return {420, 260}; }

 protected:
  // Removes every series and axis; `title` is rich text (a second line after <br>).
  void reset(const QString& title);
  // A value axis on `side` (Qt::AlignLeft or Qt::AlignBottom) from the first to the last tick of
  // study::axisTicks over [lo, hi] (about `count` ticks), titled.
  QtCharts::QValueAxis* addValueAxis(const QString& title, double lo, double hi, Qt::Alignment side, int count = 5);
  // A category axis at the bottom: category i is centred at x = i, so XY series can be put beside its boxes.
  QtCharts::QBarCategoryAxis* addCategoryAxis(const QStringList& categories);
  // Adds `series` (the chart takes it) attached to every axis the chart has now.
  void addSeries(QtCharts::QAbstractSeries* series);
};

// The colour of the i-th condition of a figure: the track colours in turn (trackColor 1..4).
QColor chartColor(std::size_t i);
// A box of QBoxPlotSeries: whiskers, quartiles and median of `b`, filled and outlined in `colour`.
QtCharts::QBoxSet* boxSet(const study::BoxStats& b, const QString& label, const QColor& colour);
// The title of a measure's value axis: its name and, when study::measureUnit knows it, the unit in brackets.
QString measureAxisTitle(const QString& measure);
// The lowest and highest of every value ({0, 1} when there are none).
std::pair<double, double> chartValueRange(const std::vector<std::vector<double>>& values);
// The title of a figure: `name` (escaped) and, when not empty, `detail` on a second, smaller line.
QString chartTitle(const QString& name, const QString& detail = {});

}  // namespace aramis::gui
