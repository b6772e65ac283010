#include "panels/plot_widget.hpp"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace aramis::gui {

QColor trackColor(int track) {
  static const std::array<QColor, 5> colors = {QColor(90, 90, 90), QColor(220, 60, 40), QColor(40, 120, 220),
                                               QColor(40, 170, 70), QColor(200, 150, 20)};
  return colors[static_cast<std::size_t>(std::clamp(track, 0, 4))];
}

PlotWidget::PlotWidget(QString x_label, QString y_label, QWidget* parent)
    : QWidget(parent), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {
  setMinimumSize(240, 120);
  setAutoFillBackground(true);
}

void PlotWidget::setSeries(std::vector<PlotSeries> series) {
  series_ = std::move(series);
  update();
}

void PlotWidget::setLimits(std::vector<PlotLimit> limits) {
  limits_ = std::move(limits);
  update();
}

void PlotWidget::appendPoint(std::size_t series, double x, double y) {
  while (series_.size() <= series) series_.push_back({QString::number(series_.size() + 1), trackColor(0), {}, {}});
  series_[series].x.push_back(x);
  series_[series].y.push_back(y);
  update();
}

void PlotWidget::clear() {
  series_.clear();
  limits_.clear();
  update();
}

std::array<double, 4> PlotWidget::extents() const {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = 0.0, y1 = -x0;
  for (const PlotSeries& s : series_) {
    for (double x : s.x) x0 = std::min(x0, x), x1 = std::max(x1, x);
    for (double y : s.y) y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  for (const PlotLimit& l : limits_) y0 = std::min(y0, l.y), y1 = std::max(y1, l.y);
  if (!(x1 > x0)) x0 = 0.0, x1 = 1.0;
  if (!(y1 > y0)) y1 = y0 + 1.0;
  return {x0, x1, y0, y1 * 1.05};
}

void PlotWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), Qt::white);
  const QRectF area(52.0, 10.0, std::max(10.0, width() - 62.0), std::max(10.0, height() - 40.0));
  const std::array<double, 4> e = extents();
  const double x0 = e[0], x1 = e[1], y0 = e[2], y1 = e[3];
  const auto map = [&](double x, double y) {
    return QPointF(area.left() + (x - x0) / (x1 - x0) * area.width(),
                   area.bottom() - (y - y0) / (y1 - y0) * area.height());
  };
  p.setPen(Qt::black);
  p.drawRect(area);
  p.drawText(QPointF(area.left(), height() - 6.0), QString::number(x0, 'g', 4));
  p.drawText(QPointF(area.right() - 40.0, height() - 6.0), QString::number(x1, 'g', 4));
  p.drawText(QPointF(area.center().x() - 30.0, height() - 6.0), x_label_);
  p.drawText(QPointF(2.0, area.top() + 10.0), QString::number(y1, 'g', 4));
  p.drawText(QPointF(2.0, area.bottom()), QString::number(y0, 'g', 4));
  p.drawText(QPointF(2.0, area.center().y()), y_label_);
  for (const PlotLimit& l : limits_) {
    p.setPen(QPen(Qt::red, 1.0, Qt::DashLine));
    const QPointF a = map(x0, l.y), b = map(x1, l.y);
    p.drawLine(a, b);
    p.drawText(a + QPointF(4.0, -3.0), l.name);
  }
  double legend_y = area.top() + 14.0;
  p.setRenderHint(QPainter::Antialiasing);
  for (const PlotSeries& s : series_) {
    QPainterPath path;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const QPointF q = map(s.x[i], s.y[i]);
      if (i == 0)
        path.moveTo(q);
      else
        path.lineTo(q);
    }
    p.setPen(QPen(s.color, 1.5));
    p.drawPath(path);
    p.drawText(QPointF(area.right() - 160.0, legend_y), s.name);
    legend_y += 14.0;
  }
}

}  // namespace aramis::gui
