#pragma once
// The learning panel's time line of one learned demonstration (thesis 3.4.5, docs/gui-panels.md): why it was
// accepted, or where and why it was rejected. One lane per learned track over the demonstration's time: the task
// part of the track (skill::TrackSpan) shaded, the detected events as markers by type; below them one row per
// tasklet of the track with every candidate end the search weighed (passed the checks / failed), the accepted
// primitive as a bar ending in its chosen end, a labelled boundary across the lane; on a rejection a red mark on
// the tasklet where the search stopped, from the time it searched from. The model is built from a
// skill::LearnOutcome by timelineModel() (no Qt); the widget paints it and explains what is under the mouse (tool
// tip, click).
#include <QWidget>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "aramis/skill/learner.hpp"

namespace aramis::gui {

struct TimelineCandidate {
  double t = 0.0;
  skill::EventType type = skill::EventType::kNone;
  bool ok = false;
  double cost = 0.0;
  std::string detail;
};

struct TimelineChosen {  // the accepted primitive of a tasklet
  double t0 = 0.0, t1 = 0.0;
  skill::EventType end = skill::EventType::kNone;
  std::string why;
};

struct TimelineRow {  // one tasklet of a learned track
  skill::TaskletRef id;
  skill::TaskletType type = skill::TaskletType::kLinear;
  std::vector<TimelineCandidate> candidates;  // by time
  std::optional<TimelineChosen> chosen;
  bool reached = false;  // the search got to it: it weighed candidates, or stopped there
  std::size_t passed() const;
};

struct TimelineLane {  // one learned track
  int track = 0;
  std::string name;
  std::optional<skill::TrackSpan> span;  // the task part (prepare passed)
  std::vector<skill::Event> events;
  std::vector<TimelineRow> rows;  // the track's tasklets in task order
};

struct TimelineStop {  // rejection: where the search stopped
  skill::TaskletRef id;
  double t = 0.0;  // the time it searched from
};

struct TimelineModel {
  double t0 = 0.0, t1 = 1.0;  // the demonstration's time (CSV time base)
  std::vector<TimelineLane> lanes;
  bool learned = false, accepted = false;
  std::optional<TimelineStop> stop;
  std::string reason;  // rejection text

  std::size_t eventCount() const;
  std::size_t candidateCount() const;
  const TimelineRow* row(const skill::TaskletRef& id) const;
};

// The model of a learned demonstration (outcome null: not learned yet, the task's learned tracks empty) over
// the demonstration's time [t0, t1] (widened to the prepared signals).
TimelineModel timelineModel(const skill::Task& task, const skill::LearnOutcome* outcome, double t0, double t1);

class DecompositionTimeline : public QWidget {
 public:
  explicit DecompositionTimeline(QWidget* parent = nullptr);

  void setModel(TimelineModel model);
  const TimelineModel& model() const { return model_; }

  // Geometry, for tool tips and tests: x of a time, y of a lane's event row and of a tasklet's row (-1: none).
  int xOf(double t) const;
  int eventY(std::size_t lane) const;
  int rowY(const skill::TaskletRef& id) const;
  // What is drawn at a point (events, candidates, the chosen end, the stop), as tool-tip text; empty: nothing.
  QString explain(const QPoint& at) const;

  std::function<void(const QString&)> on_explain;  // a click on something explained

  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;

 protected:
  bool event(QEvent* event) override;
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;

 private:
  int laneTop(std::size_t lane) const;
  int laneHeight(std::size_t lane) const;
  int contentHeight() const;
  void paintLegend(QPainter& p) const;
  void paintAxis(QPainter& p) const;
  void paintLane(QPainter& p, std::size_t lane) const;
  void paintEvents(QPainter& p, const TimelineLane& lane, int y) const;
  void paintRow(QPainter& p, const TimelineLane& lane, const TimelineRow& row, int y) const;
  void paintBoundaries(QPainter& p, std::size_t lane) const;
  void paintStop(QPainter& p, std::size_t lane, int y) const;
  QStringList explainEvents(const TimelineLane& lane, int x) const;
  QStringList explainRow(const TimelineRow& row, int x) const;

  TimelineModel model_;
};

}  // namespace aramis::gui
