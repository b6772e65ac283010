#include "panels/keyframe_timeline.hpp"

#include <QMouseEvent>
#include <QPainter>
#include <algorithm>
#include <cmath>

#include "panels/plot_widget.hpp"

namespace aramis::gui {

namespace {
constexpr int kTimelineLeft = 70, kTimelineRight = 16, kTop = 18, kRowHeight = 24, kMarker = 6;
}

KeyFrameTimeline::KeyFrameTimeline(QWidget* parent) : QWidget(parent) {
  setMinimumHeight(kTop + 2 * kRowHeight + 20);
  setMouseTracking(false);
}

void KeyFrameTimeline::setPlans(const std::map<int, trajectory::KeyFramePlan>* plans, std::vector<int> rows) {
  plans_ = plans;
  rows_ = std::move(rows);
  setMinimumHeight(kTop + static_cast<int>(std::max<std::size_t>(rows_.size(), 2)) * kRowHeight + 20);
  update();
}

void KeyFrameTimeline::setSelection(std::optional<KeyFrameRef> selection) {
  selection_ = selection;
  update();
}

void KeyFrameTimeline::setCursor(double t_s) {
  cursor_s_ = t_s;
  update();
}

std::pair<double, double> KeyFrameTimeline::span() const {
  if (dragging_) return drag_span_;
  double t0 = 0.0, t1 = 1.0;
  if (plans_)
    for (int track : rows_) {
      const auto it = plans_->find(track);
      if (it == plans_->end()) continue;
      for (const trajectory::KeyFrame& k : it->second.keyframes) t0 = std::min(t0, k.t), t1 = std::max(t1, k.t);
    }
  return {t0, t1 + 0.1 * (t1 - t0) + 0.5};
}

int KeyFrameTimeline::xOf(double t) const {
  const auto [t0, t1] = span();
  return kTimelineLeft +
         static_cast<int>(std::lround((t - t0) / (t1 - t0) * (width() - kTimelineLeft - kTimelineRight)));
}

double KeyFrameTimeline::timeAt(int x) const {
  const auto [t0, t1] = span();
  return t0 + (t1 - t0) * static_cast<double>(x - kTimelineLeft) /
                  static_cast<double>(std::max(1, width() - kTimelineLeft - kTimelineRight));
}

int KeyFrameTimeline::rowY(std::size_t row) const { return kTop + static_cast<int>(row) * kRowHeight + kRowHeight / 2; }

QPoint KeyFrameTimeline::markerPosition(const KeyFrameRef& ref) const {
  const auto row = std::find(rows_.begin(), rows_.end(), ref.track);
  if (!plans_ || row == rows_.end()) return {-1, -1};
  const trajectory::KeyFramePlan& plan = plans_->at(ref.track);
  return {xOf(plan.keyframes.at(ref.index).t), rowY(static_cast<std::size_t>(row - rows_.begin()))};
}

void KeyFrameTimeline::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(250, 250, 250));
  p.setRenderHint(QPainter::Antialiasing);
  const auto [t0, t1] = span();
  p.setPen(Qt::gray);
  for (double t = std::ceil(t0); t <= t1; t += 1.0) {
    p.drawLine(xOf(t), kTop - 4, xOf(t), height() - 14);
    p.drawText(xOf(t) - 6, height() - 2, QString::number(t, 'g', 3));
  }
  p.setPen(QPen(Qt::darkMagenta, 1.0, Qt::DashLine));
  p.drawLine(xOf(cursor_s_), 2, xOf(cursor_s_), height() - 14);
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const int track = rows_[r];
    p.setPen(Qt::black);
    p.drawText(4, rowY(r) + 5, tr("track %1").arg(track));
    p.setPen(QPen(trackColor(track), 2.0));
    p.drawLine(kTimelineLeft, rowY(r), width() - kTimelineRight, rowY(r));
    if (!plans_ || !plans_->count(track)) continue;
    const trajectory::KeyFramePlan& plan = plans_->at(track);
    for (std::size_t i = 0; i < plan.keyframes.size(); ++i) {
      const bool selected = selection_ && *selection_ == KeyFrameRef{track, i};
      p.setBrush(selected ? QColor(Qt::yellow) : trackColor(track));
      p.setPen(QPen(Qt::black, selected ? 2.0 : 1.0));
      p.drawEllipse(QPoint(xOf(plan.keyframes[i].t), rowY(r)), kMarker, kMarker);
    }
  }
}

void KeyFrameTimeline::mousePressEvent(QMouseEvent* event) {
  std::optional<KeyFrameRef> hit;
  int best = 3 * kMarker;
  if (plans_)
    for (int track : rows_) {
      if (!plans_->count(track)) continue;
      for (std::size_t i = 0; i < plans_->at(track).keyframes.size(); ++i) {
        const QPoint d = markerPosition({track, i}) - event->pos();
        if (d.manhattanLength() < best) best = d.manhattanLength(), hit = KeyFrameRef{track, i};
      }
    }
  drag_span_ = span();
  dragging_ = hit.has_value();
  setSelection(hit);
  if (on_selected) on_selected(hit);
}

void KeyFrameTimeline::mouseMoveEvent(QMouseEvent* event) {
  if (!dragging_ || !selection_ || !on_moved) return;
  on_moved(*selection_, timeAt(event->pos().x()));
  update();
}

void KeyFrameTimeline::mouseReleaseEvent(QMouseEvent* event) {
  if (dragging_ && selection_ && on_moved) on_moved(*selection_, timeAt(event->pos().x()));
  dragging_ = false;
  update();
}

}  // namespace aramis::gui
