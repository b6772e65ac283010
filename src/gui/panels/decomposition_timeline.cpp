#include "panels/decomposition_timeline.hpp"

#include <QHelpEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QToolTip>
#include <algorithm>
#include <cmath>

#include "panels/plot_widget.hpp"

namespace aramis::gui {

namespace {

constexpr int kLeft = 118, kRight = 14, kLegend = 24, kEventRow = 26, kRow = 16, kLaneGap = 10, kAxis = 24;
constexpr int kEventLift = 4;  // clusters above the middle of the event row, instants below
constexpr int kPick = 5;       // pixels either side of a mark that explain() picks it

const QColor kPassed(0, 150, 60), kFailed(120, 120, 120), kStop(215, 0, 0), kChosen(20, 20, 20);

QColor eventColor(skill::EventType type) {
  switch (type) {
    case skill::EventType::kCluster: return {0, 130, 140};
    case skill::EventType::kGripOpen:
    case skill::EventType::kGripClose: return {205, 110, 0};
    case skill::EventType::kTurningPoint: return {130, 40, 170};
    default: return {90, 90, 90};
  }
}

QString seconds(double t) { return QString::number(t, 'f', 3) + " s"; }

QString typeName(skill::EventType type) { return QString::fromLatin1(skill::toString(type)); }

// The marker of an event type at `c` (clusters: a disc; grip close: a filled down triangle; grip open: an open up
// triangle; turning point: a diamond).
void drawEventGlyph(QPainter& p, skill::EventType type, QPointF c) {
  const QColor colour = eventColor(type);
  p.setPen(QPen(colour.darker(130), 1.2));
  p.setBrush(colour);
  const double r = 4.5;
  switch (type) {
    case skill::EventType::kCluster: p.drawEllipse(c, r, r); return;
    case skill::EventType::kGripClose:
      p.drawPolygon(QPolygonF({c + QPointF(-r, -r), c + QPointF(r, -r), c + QPointF(0, r)}));
      return;
    case skill::EventType::kGripOpen:
      p.setBrush(Qt::white);
      p.drawPolygon(QPolygonF({c + QPointF(-r, r), c + QPointF(r, r), c + QPointF(0, -r)}));
      return;
    case skill::EventType::kTurningPoint:
      p.drawPolygon(QPolygonF({c + QPointF(0, -r), c + QPointF(r, 0), c + QPointF(0, r), c + QPointF(-r, 0)}));
      return;
    default: p.drawRect(QRectF(c - QPointF(r - 1, r - 1), c + QPointF(r - 1, r - 1)));
  }
}

// A weighed candidate end: passed its checks, a green tick; failed, a grey cross.
void drawCandidate(QPainter& p, bool ok, QPointF c) {
  if (ok) {
    p.setPen(QPen(kPassed, 2.4));
    p.drawLine(c + QPointF(0, -5), c + QPointF(0, 5));
    return;
  }
  p.setPen(QPen(kFailed, 1.3));
  p.drawLine(c + QPointF(-2.5, -2.5), c + QPointF(2.5, 2.5));
  p.drawLine(c + QPointF(-2.5, 2.5), c + QPointF(2.5, -2.5));
}

void drawChosen(QPainter& p, QPointF c) {
  p.setPen(QPen(kChosen, 1.2));
  p.setBrush(kPassed);
  p.drawPolygon(QPolygonF({c + QPointF(0, -6), c + QPointF(5, 0), c + QPointF(0, 6), c + QPointF(-5, 0)}));
}

void drawStopGlyph(QPainter& p, QPointF c) {
  p.setPen(QPen(kStop, 2.6));
  p.drawLine(c + QPointF(-4.5, -4.5), c + QPointF(4.5, 4.5));
  p.drawLine(c + QPointF(-4.5, 4.5), c + QPointF(4.5, -4.5));
}

double niceStep(double span, int pixels) {
  const double wanted = span * 60.0 / std::max(pixels, 60);  // a tick every ~60 px
  for (double step : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0})
    if (step >= wanted) return step;
  return 600.0;
}

template <class Model>  // TimelineModel, const or not
auto findRow(Model& m, const skill::TaskletRef& id) -> decltype(&m.lanes.front().rows.front()) {
  for (auto& lane : m.lanes)
    for (auto& row : lane.rows)
      if (row.id == id) return &row;
  return nullptr;
}

TimelineLane laneOf(const skill::TrackDef& track) {
  TimelineLane lane{track.id, track.name, std::nullopt, {}, {}};
  for (const skill::TaskletDef& d : track.tasklets) lane.rows.push_back({d.id, d.type, {}, std::nullopt, false});
  return lane;
}

void addPrepared(TimelineModel& m, const skill::Prepared& prepared) {
  for (TimelineLane& lane : m.lanes) {
    if (const auto s = prepared.spans.find(lane.track); s != prepared.spans.end()) lane.span = s->second;
    if (const auto e = prepared.events.find(lane.track); e != prepared.events.end()) lane.events = e->second;
    if (const auto s = prepared.signals.find(lane.track); s != prepared.signals.end() && s->second.size() > 0) {
      m.t0 = std::min(m.t0, s->second.t.front());
      m.t1 = std::max(m.t1, s->second.t.back());
    }
  }
}

void addTrace(TimelineModel& m, const skill::SearchTrace& trace) {
  for (const skill::TaskletTrace& t : trace.tasklets) {
    TimelineRow* row = findRow(m, t.id);
    if (!row) continue;
    row->reached = !t.candidates.empty();
    for (const skill::CandidateTrace& c : t.candidates)
      row->candidates.push_back({c.t1, c.type, c.ok, c.cost, c.detail});
  }
}

void addPrimitives(TimelineModel& m, const std::vector<skill::PrimitiveSpan>& primitives) {
  for (const skill::PrimitiveSpan& p : primitives)
    if (TimelineRow* row = findRow(m, p.id)) row->chosen = TimelineChosen{p.t0, p.t1, p.end, p.why};
}

}  // namespace

std::size_t TimelineRow::passed() const {
  return static_cast<std::size_t>(
      std::count_if(candidates.begin(), candidates.end(), [](const TimelineCandidate& c) { return c.ok; }));
}

std::size_t TimelineModel::eventCount() const {
  std::size_t n = 0;
  for (const TimelineLane& lane : lanes) n += lane.events.size();
  return n;
}

std::size_t TimelineModel::candidateCount() const {
  std::size_t n = 0;
  for (const TimelineLane& lane : lanes)
    for (const TimelineRow& row : lane.rows) n += row.candidates.size();
  return n;
}

const TimelineRow* TimelineModel::row(const skill::TaskletRef& id) const { return findRow(*this, id); }

TimelineModel timelineModel(const skill::Task& task, const skill::LearnOutcome* outcome, double t0, double t1) {
  TimelineModel m;
  m.t0 = t0;
  m.t1 = t1;
  for (const skill::TrackDef& track : task.tracks)
    if (track.learned) m.lanes.push_back(laneOf(track));
  if (outcome) {
    m.learned = true;
    m.accepted = outcome->accepted;
    m.reason = outcome->reason;
    if (outcome->prepared_ok) addPrepared(m, outcome->prepared);
    addTrace(m, outcome->decomposition.trace);
    addPrimitives(m, outcome->decomposition.primitives);
    const skill::SearchTrace& trace = outcome->decomposition.trace;
    if (!m.accepted && trace.stopped_at.track != 0) m.stop = TimelineStop{trace.stopped_at, trace.stopped_from_t};
    if (TimelineRow* row = m.stop ? findRow(m, m.stop->id) : nullptr) row->reached = true;
  }
  if (!(m.t1 > m.t0)) m.t1 = m.t0 + 1.0;
  return m;
}

DecompositionTimeline::DecompositionTimeline(QWidget* parent) : QWidget(parent) {
  setMouseTracking(false);
  setMinimumHeight(contentHeight());
}

void DecompositionTimeline::setModel(TimelineModel model) {
  model_ = std::move(model);
  setMinimumHeight(contentHeight());
  updateGeometry();
  update();
}

QSize DecompositionTimeline::sizeHint() const { return {760, contentHeight()}; }
QSize DecompositionTimeline::minimumSizeHint() const { return {kLeft + 200, contentHeight()}; }

int DecompositionTimeline::xOf(double t) const {
  const double w = std::max(1, width() - kLeft - kRight);
  return kLeft + static_cast<int>(std::lround((t - model_.t0) / (model_.t1 - model_.t0) * w));
}

int DecompositionTimeline::laneHeight(std::size_t lane) const {
  return kEventRow + static_cast<int>(model_.lanes.at(lane).rows.size()) * kRow + kLaneGap;
}

int DecompositionTimeline::laneTop(std::size_t lane) const {
  int y = kLegend;
  for (std::size_t i = 0; i < lane; ++i) y += laneHeight(i);
  return y;
}

int DecompositionTimeline::contentHeight() const {
  return laneTop(model_.lanes.size()) + kAxis + (model_.lanes.empty() ? 2 * kEventRow : 0);
}

int DecompositionTimeline::eventY(std::size_t lane) const { return laneTop(lane) + kEventRow / 2; }

int DecompositionTimeline::rowY(const skill::TaskletRef& id) const {
  for (std::size_t l = 0; l < model_.lanes.size(); ++l)
    for (std::size_t r = 0; r < model_.lanes[l].rows.size(); ++r)
      if (model_.lanes[l].rows[r].id == id) return laneTop(l) + kEventRow + static_cast<int>(r) * kRow + kRow / 2;
  return -1;
}

void DecompositionTimeline::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), Qt::white);
  p.setRenderHint(QPainter::Antialiasing);
  QFont small = font();
  small.setPointSizeF(std::max(7.0, font().pointSizeF() - 1.0));
  p.setFont(small);
  paintAxis(p);
  for (std::size_t lane = 0; lane < model_.lanes.size(); ++lane) paintLane(p, lane);
  paintLegend(p);
  if (!model_.learned) {
    p.setPen(kFailed);
    p.drawText(QRect(kLeft, 0, width() - kLeft - kRight, kLegend), Qt::AlignRight | Qt::AlignVCenter,
               tr("not learned yet: Get Primitives"));
  }
}

void DecompositionTimeline::paintLegend(QPainter& p) const {
  const int y = kLegend / 2;
  int x = 8;
  const auto label = [&](const QString& text) {
    p.setPen(Qt::black);
    p.drawText(x + 9, y + p.fontMetrics().ascent() / 2 - 1, text);
    x += 9 + p.fontMetrics().horizontalAdvance(text) + 14;
  };
  for (skill::EventType t : {skill::EventType::kCluster, skill::EventType::kGripClose, skill::EventType::kGripOpen,
                             skill::EventType::kTurningPoint}) {
    drawEventGlyph(p, t, QPointF(x + 3, y));
    label(typeName(t));
  }
  drawCandidate(p, true, QPointF(x + 3, y));
  label(tr("candidate passed"));
  drawCandidate(p, false, QPointF(x + 3, y));
  label(tr("failed"));
  drawChosen(p, QPointF(x + 3, y));
  label(tr("chosen end"));
  drawStopGlyph(p, QPointF(x + 3, y));
  label(tr("search stopped"));
}

void DecompositionTimeline::paintAxis(QPainter& p) const {
  const int bottom = laneTop(model_.lanes.size());
  const double step = niceStep(model_.t1 - model_.t0, width() - kLeft - kRight);
  for (double t = std::ceil(model_.t0 / step) * step; t <= model_.t1 + 1e-9; t += step) {
    p.setPen(QColor(232, 232, 232));
    p.drawLine(xOf(t), kLegend, xOf(t), bottom);
    p.setPen(Qt::darkGray);
    p.drawLine(xOf(t), bottom, xOf(t), bottom + 4);
    const QString text = QString::number(t, 'g', 4);
    p.drawText(xOf(t) - p.fontMetrics().horizontalAdvance(text) / 2, bottom + 16, text);
  }
  p.drawText(4, bottom + 16, tr("t [s]"));
}

void DecompositionTimeline::paintLane(QPainter& p, std::size_t l) const {
  const TimelineLane& lane = model_.lanes[l];
  const int top = laneTop(l), bottom = top + laneHeight(l) - kLaneGap, right = width() - kRight;
  // Outside the task part (idle chunks, or nothing known yet): grey; the task part: the track's colour, faint.
  p.fillRect(QRect(kLeft, top, right - kLeft, bottom - top), QColor(222, 222, 222));
  if (lane.span) {
    QColor tint = trackColor(lane.track);
    tint.setAlpha(26);
    p.fillRect(QRect(QPoint(xOf(lane.span->t0), top), QPoint(xOf(lane.span->t1), bottom)), QColor(255, 255, 255));
    p.fillRect(QRect(QPoint(xOf(lane.span->t0), top), QPoint(xOf(lane.span->t1), bottom)), tint);
  }
  for (std::size_t r = 0; r < lane.rows.size(); r += 2)
    p.fillRect(QRect(0, top + kEventRow + static_cast<int>(r) * kRow, right, kRow), QColor(0, 0, 0, 10));
  p.setPen(QPen(trackColor(lane.track), 1.0));
  p.setBrush(Qt::NoBrush);
  p.drawRect(QRect(kLeft, top, right - kLeft, bottom - top));
  QFont bold = p.font();
  bold.setBold(true);
  p.save();
  p.setFont(bold);
  p.setPen(trackColor(lane.track).darker(120));
  p.drawText(QRect(4, top, kLeft - 8, kEventRow), Qt::AlignLeft | Qt::AlignVCenter,
             tr("%1 %2").arg(lane.track).arg(QString::fromStdString(lane.name)));
  p.restore();
  paintBoundaries(p, l);
  paintEvents(p, lane, eventY(l));
  for (const TimelineRow& row : lane.rows) paintRow(p, lane, row, rowY(row.id));
  if (model_.stop && model_.stop->id.track == lane.track) paintStop(p, l, rowY(model_.stop->id));
}

// Clusters (with their rest, arrival to departure) in the upper half of the row, the instants (grip changes,
// turning points) in the lower half and on top, so that many clusters do not hide them.
void DecompositionTimeline::paintEvents(QPainter& p, const TimelineLane& lane, int y) const {
  for (const skill::Event& e : lane.events) {
    if (e.type != skill::EventType::kCluster) continue;
    if (e.t_leave > e.t) {
      p.setPen(QPen(eventColor(e.type), 3.0, Qt::SolidLine, Qt::FlatCap));
      p.drawLine(xOf(e.t), y - kEventLift, xOf(e.t_leave), y - kEventLift);
    }
    drawEventGlyph(p, e.type, QPointF(xOf(e.t), y - kEventLift));
  }
  for (const skill::Event& e : lane.events)
    if (e.type != skill::EventType::kCluster) drawEventGlyph(p, e.type, QPointF(xOf(e.t), y + kEventLift));
}

// Chosen ends: a dashed line across the lane (events above, all tasklets' rows below); paintRow labels them.
void DecompositionTimeline::paintBoundaries(QPainter& p, std::size_t l) const {
  const int top = laneTop(l), bottom = top + laneHeight(l) - kLaneGap;
  for (const TimelineRow& row : model_.lanes[l].rows) {
    if (!row.chosen) continue;
    const int x = xOf(row.chosen->t1);
    p.setPen(QPen(QColor(60, 60, 60, 150), 1.0, Qt::DashLine));
    p.drawLine(x, top + 2, x, bottom);
  }
}

void DecompositionTimeline::paintRow(QPainter& p, const TimelineLane& lane, const TimelineRow& row, int y) const {
  const bool stopped = model_.stop && model_.stop->id == row.id;
  const QString label =
      tr("%1 %2").arg(QString::fromStdString(row.id.str()), QString::fromLatin1(skill::toString(row.type)));
  const QString counts = row.reached ? tr("%1/%2").arg(row.passed()).arg(row.candidates.size()) : QString("-");
  p.save();
  QFont f = p.font();
  f.setBold(stopped);
  p.setFont(f);
  p.setPen(stopped ? kStop : (row.reached || !model_.learned ? QColor(Qt::black) : kFailed));
  const QRect cell(12, y - kRow / 2, kLeft - 18, kRow);
  p.drawText(cell, Qt::AlignLeft | Qt::AlignVCenter, label);
  p.drawText(cell, Qt::AlignRight | Qt::AlignVCenter, counts);
  p.restore();
  if (row.chosen) {
    QColor bar = trackColor(lane.track);
    bar.setAlpha(70);
    p.fillRect(QRect(QPoint(xOf(row.chosen->t0), y - 4), QPoint(xOf(row.chosen->t1), y + 4)), bar);
  }
  for (const TimelineCandidate& c : row.candidates) drawCandidate(p, c.ok, QPointF(xOf(c.t), y));
  if (row.chosen) {
    const int x = xOf(row.chosen->t1);
    drawChosen(p, QPointF(x, y));
    const QString id = QString::fromStdString(row.id.str());
    QFont bold = p.font();
    bold.setBold(true);
    p.save();
    p.setFont(bold);
    const int w = p.fontMetrics().horizontalAdvance(id) + 4;
    const bool fits_left = x - xOf(row.chosen->t0) > w + 8;
    const QRect box(fits_left ? x - 7 - w : x + 7, y - kRow / 2 + 1, w, kRow - 2);
    p.fillRect(box, QColor(255, 255, 255, 210));
    p.setPen(kChosen);
    p.drawText(box, Qt::AlignCenter, id);
    p.restore();
  } else if (model_.learned && !row.reached) {
    p.setPen(kFailed);
    p.drawText(QRect(kLeft + 6, y - kRow / 2, 200, kRow), Qt::AlignLeft | Qt::AlignVCenter, tr("not reached"));
  }
}

// Where the search stopped: a red line at the time it searched from and a hatched band to the track's end (no
// candidate there passed, or there was none), and "search stopped" left of the line.
void DecompositionTimeline::paintStop(QPainter& p, std::size_t l, int y) const {
  const TimelineLane& lane = model_.lanes[l];
  const double end = lane.span ? lane.span->t1 : model_.t1;
  const int x = xOf(model_.stop->t);
  QColor band = kStop;
  band.setAlpha(40);
  const QRect r(QPoint(x, y - kRow / 2 + 1), QPoint(std::max(x + 4, xOf(end)), y + kRow / 2 - 1));
  p.fillRect(r, band);
  p.fillRect(r, QBrush(QColor(215, 0, 0, 90), Qt::BDiagPattern));
  p.setPen(QPen(kStop, 2.0));
  p.drawLine(x, laneTop(l) + 2, x, y + kRow / 2);
  drawStopGlyph(p, QPointF(x, y));
  QFont bold = p.font();
  bold.setBold(true);
  p.save();
  p.setFont(bold);
  const QString text = tr("search stopped at %1").arg(QString::fromStdString(model_.stop->id.str()));
  const int w = p.fontMetrics().horizontalAdvance(text) + 6;
  const QRect box(std::max(kLeft + 2, x - 9 - w), y - kRow / 2, w, kRow);
  p.fillRect(box, QColor(255, 255, 255, 220));
  p.setPen(kStop);
  p.drawText(box, Qt::AlignCenter, text);
  p.restore();
}

QStringList DecompositionTimeline::explainEvents(const TimelineLane& lane, int x) const {
  QStringList lines;
  for (const skill::Event& e : lane.events) {
    const bool on = std::abs(xOf(e.t) - x) <= kPick || (x >= xOf(e.t) && x <= xOf(e.t_leave));
    if (!on) continue;
    QString line = tr("event %1 at t=%2").arg(typeName(e.type), seconds(e.t));
    if (e.t_leave > e.t) line += tr(", left at t=%1").arg(seconds(e.t_leave));
    lines << line;
  }
  return lines;
}

QStringList DecompositionTimeline::explainRow(const TimelineRow& row, int x) const {
  QStringList lines;
  if (row.chosen && std::abs(xOf(row.chosen->t1) - x) <= kPick)
    lines << tr("chosen end of %1 at t=%2: %3")
                 .arg(QString::fromStdString(row.id.str()), seconds(row.chosen->t1),
                      QString::fromStdString(row.chosen->why));
  std::vector<const TimelineCandidate*> near;
  for (const TimelineCandidate& c : row.candidates)
    if (std::abs(xOf(c.t) - x) <= kPick) near.push_back(&c);
  std::sort(near.begin(), near.end(),
            [&](const auto* a, const auto* b) { return std::abs(xOf(a->t) - x) < std::abs(xOf(b->t) - x); });
  for (std::size_t i = 0; i < std::min<std::size_t>(near.size(), 6); ++i) {
    const TimelineCandidate& c = *near[i];
    const QString verdict = c.ok ? tr("passed, cost %1").arg(c.cost, 0, 'f', 3) : tr("failed");
    lines << tr("%1 candidate %2 at t=%3: %4 - %5")
                 .arg(QString::fromStdString(row.id.str()), typeName(c.type), seconds(c.t), verdict,
                      QString::fromStdString(c.detail));
  }
  if (near.size() > 6) lines << tr("... and %1 more here").arg(near.size() - 6);
  if (model_.stop && model_.stop->id == row.id && x >= xOf(model_.stop->t) - kPick)
    lines << tr("search stopped at %1, searching from t=%2: %3")
                 .arg(QString::fromStdString(row.id.str()), seconds(model_.stop->t),
                      QString::fromStdString(model_.reason));
  return lines;
}

QString DecompositionTimeline::explain(const QPoint& at) const {
  for (std::size_t l = 0; l < model_.lanes.size(); ++l) {
    const TimelineLane& lane = model_.lanes[l];
    if (at.y() < laneTop(l) || at.y() >= laneTop(l) + laneHeight(l) - kLaneGap) continue;
    if (at.y() < laneTop(l) + kEventRow) return explainEvents(lane, at.x()).join('\n');
    const std::size_t r = static_cast<std::size_t>((at.y() - laneTop(l) - kEventRow) / kRow);
    if (r >= lane.rows.size()) return {};
    const TimelineRow& row = lane.rows[r];
    if (at.x() < kLeft)
      return tr("%1 (%2): %3 of %4 candidate ends passed")
          .arg(QString::fromStdString(row.id.str()), QString::fromLatin1(skill::toString(row.type)))
          .arg(row.passed())
          .arg(row.candidates.size());
    return explainRow(row, at.x()).join('\n');
  }
  return {};
}

bool DecompositionTimeline::event(QEvent* e) {
  if (e->type() != QEvent::ToolTip) return QWidget::event(e);
  auto* help = static_cast<QHelpEvent*>(e);
  const QString text = explain(help->pos());
  if (text.isEmpty()) {
    QToolTip::hideText();
    e->ignore();
  } else {
    QToolTip::showText(help->globalPos(), text, this);
  }
  return true;
}

void DecompositionTimeline::mousePressEvent(QMouseEvent* e) {
  const QString text = explain(e->pos());
  if (!text.isEmpty() && on_explain) on_explain(text);
}

}  // namespace aramis::gui
