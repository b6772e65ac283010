#include "panels/box_plot_widget.hpp"

#include <QPainter>
#include <algorithm>
#include <cmath>

#include "panels/plot_widget.hpp"

namespace aramis::gui {

BoxPlotWidget::BoxPlotWidget(QWidget* parent) : QWidget(parent) {
  setMinimumSize(240, 160);
  setAutoFillBackground(true);
}

void BoxPlotWidget::setMeasure(const QString& title, const std::vector<QString>& conditions,
                               const std::vector<std::vector<double>>& values) {
  title_ = title;
  conditions_ = conditions;
  points_.assign(conditions.size(), {});
  for (const std::vector<double>& subject : values)
    for (std::size_t c = 0; c < subject.size() && c < points_.size(); ++c)
      if (std::isfinite(subject[c])) points_[c].push_back(subject[c]);
  boxes_.clear();
  lo_ = 0.0, hi_ = 1.0;
  bool first = true;
  for (const std::vector<double>& p : points_) {
    boxes_.push_back(p.empty() ? study::BoxStats{} : study::boxStats(p));
    for (double v : p) {
      lo_ = first ? v : std::min(lo_, v), hi_ = first ? v : std::max(hi_, v);
      first = false;
    }
  }
  if (!(hi_ > lo_)) hi_ = lo_ + 1.0;
  const double pad = 0.05 * (hi_ - lo_);
  lo_ -= pad, hi_ += pad;
  update();
}

void BoxPlotWidget::clear() { setMeasure({}, {}, {}); }

double BoxPlotWidget::yOf(double v, const QRectF& area) const {
  return area.bottom() - (v - lo_) / (hi_ - lo_) * area.height();
}

void BoxPlotWidget::drawAxis(QPainter& p, const QRectF& area) const {
  p.setPen(palette().color(QPalette::WindowText));
  p.drawLine(area.bottomLeft(), area.topLeft());
  for (double t : study::axisTicks(lo_, hi_, 5)) {
    if (t < lo_ - 1e-12 * std::abs(hi_ - lo_) || t > hi_ + 1e-12 * std::abs(hi_ - lo_)) continue;
    const double y = yOf(t, area);
    p.drawLine(QPointF(area.left() - 4, y), QPointF(area.left(), y));
    p.drawText(QRectF(0, y - 8, area.left() - 6, 16), Qt::AlignRight | Qt::AlignVCenter, QString::number(t, 'g', 4));
  }
  p.drawText(QRectF(area.left(), 2, area.width(), 18), Qt::AlignCenter, title_);
}

void BoxPlotWidget::drawBox(QPainter& p, std::size_t c, const QRectF& area) const {
  const double slot = area.width() / static_cast<double>(conditions_.size());
  const double x = area.left() + slot * (static_cast<double>(c) + 0.5), w = std::min(slot * 0.5, 60.0);
  const QColor colour = trackColor(static_cast<int>(c % 4) + 1);
  p.setPen(palette().color(QPalette::WindowText));
  p.drawText(QRectF(x - slot / 2, area.bottom() + 4, slot, 18), Qt::AlignCenter, conditions_[c]);
  const study::BoxStats& b = boxes_[c];
  if (b.n == 0) return;
  p.setPen(QPen(colour.darker(140), 1.5));
  p.drawLine(QPointF(x, yOf(b.whisker_lo, area)), QPointF(x, yOf(b.q1, area)));
  p.drawLine(QPointF(x, yOf(b.q3, area)), QPointF(x, yOf(b.whisker_hi, area)));
  for (double v : {b.whisker_lo, b.whisker_hi})
    p.drawLine(QPointF(x - w / 4, yOf(v, area)), QPointF(x + w / 4, yOf(v, area)));
  p.setBrush(colour.lighter(160));
  p.drawRect(QRectF(QPointF(x - w / 2, yOf(b.q3, area)), QPointF(x + w / 2, yOf(b.q1, area))));
  p.setPen(QPen(colour.darker(180), 2.5));
  p.drawLine(QPointF(x - w / 2, yOf(b.median, area)), QPointF(x + w / 2, yOf(b.median, area)));
  for (std::size_t k = 0; k < points_[c].size(); ++k) {  // subjects side by side, a fixed spread
    const double v = points_[c][k];
    const QPointF at(x + w * 0.35 * (static_cast<double>(k % 5) / 2.0 - 1.0), yOf(v, area));
    p.setPen(Qt::NoPen);
    p.setBrush(colour.darker(150));
    p.drawEllipse(at, 2.5, 2.5);
    if (v >= b.whisker_lo && v <= b.whisker_hi) continue;
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(Qt::red, 1.5));  // an outlier: ringed
    p.drawEllipse(at, 5.0, 5.0);
  }
}

void BoxPlotWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  const QRectF area(QPointF(56, 24), QPointF(width() - 12.0, height() - 26.0));
  if (conditions_.empty() || area.width() < 10 || area.height() < 10) {
    p.drawText(rect(), Qt::AlignCenter, tr("no measures"));
    return;
  }
  drawAxis(p, area);
  for (std::size_t c = 0; c < conditions_.size(); ++c) drawBox(p, c, area);
}

}  // namespace aramis::gui
