#pragma once
// The timeline of the key-frame editor (fig. 3.25): one row per included track, a marker per key-frame at its
// time. A click selects the nearest marker; dragging it moves the key-frame in time (kept strictly between its
// neighbours). The timeline shows the editor's plans, it owns none: the editor sets them and gets callbacks.
#include <QWidget>
#include <functional>
#include <map>
#include <optional>

#include "aramis/trajectory/keyframe_plan.hpp"

namespace aramis::gui {

struct KeyFrameRef {
  int track = 0;
  std::size_t index = 0;
  bool operator==(const KeyFrameRef&) const = default;
};

class KeyFrameTimeline : public QWidget {
 public:
  explicit KeyFrameTimeline(QWidget* parent = nullptr);

  // The plans of the included tracks, by track id.
  void setPlans(const std::map<int, trajectory::KeyFramePlan>* plans, std::vector<int> rows);
  void setSelection(std::optional<KeyFrameRef> selection);
  void setCursor(double t_s);
  std::optional<KeyFrameRef> selection() const { return selection_; }

  // Geometry, for the editor and tests: where a key-frame's marker is drawn, and the time at an x position.
  QPoint markerPosition(const KeyFrameRef& ref) const;
  double timeAt(int x) const;

  std::function<void(std::optional<KeyFrameRef>)> on_selected;
  std::function<void(const KeyFrameRef&, double t_s)> on_moved;  // while dragging

  QSize sizeHint() const override { return {480, 110}; }

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  std::pair<double, double> span() const;
  int xOf(double t) const;
  int rowY(std::size_t row) const;

  const std::map<int, trajectory::KeyFramePlan>* plans_ = nullptr;
  std::vector<int> rows_;
  std::optional<KeyFrameRef> selection_;
  double cursor_s_ = 0.0;
  bool dragging_ = false;
  std::pair<double, double> drag_span_{0.0, 1.0};  // the span is frozen while dragging
};

}  // namespace aramis::gui
