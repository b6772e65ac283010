#include "panels/learning_panel.hpp"

#include <QCheckBox>
#include <QDateTime>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSplitter>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <set>

#include "aramis/skill/features.hpp"
#include "aramis/skill/knowledge_base.hpp"
#include "aramis/trajectory/recorded_plan.hpp"
#include "background_task.hpp"
#include "panels/decomposition_timeline.hpp"

namespace aramis::gui {

namespace {

QTableWidgetItem* cell(const QString& text, const QVariant& data = {}) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  if (data.isValid()) item->setData(Qt::UserRole, data);
  return item;
}

QTableWidget* table(const QStringList& headers) {
  auto* t = new QTableWidget(0, headers.size());
  t->setHorizontalHeaderLabels(headers);
  t->setSelectionBehavior(QAbstractItemView::SelectRows);
  t->setSelectionMode(QAbstractItemView::ExtendedSelection);
  t->horizontalHeader()->setStretchLastSection(true);
  t->verticalHeader()->hide();
  return t;
}

std::vector<int> selectedRows(const QTableWidget* t) {
  std::set<int> rows;
  for (const QModelIndex& i : t->selectionModel()->selectedRows()) rows.insert(i.row());
  return {rows.begin(), rows.end()};
}

// The recording's time: the first to the last sample of any track ({0, 1} when empty).
std::pair<double, double> timeRange(const io::Recording& r) {
  double t0 = 1e300, t1 = -1e300;
  for (const auto& [track, s] : r.tracks)
    if (!s.empty()) t0 = std::min(t0, s.front().t), t1 = std::max(t1, s.back().t);
  return t0 <= t1 ? std::pair{t0, t1} : std::pair{0.0, 1.0};
}

// The summary under the time line: what learning said about the demonstration.
QString summary(const skill::LearnOutcome& o) {
  if (o.accepted)
    return QObject::tr("accepted: %1 primitives (%2 search nodes)")
        .arg(o.decomposition.primitives.size())
        .arg(o.decomposition.nodes);
  if (!o.prepared_ok) return QObject::tr("rejected before decomposition: %1").arg(QString::fromStdString(o.reason));
  return QObject::tr("rejected: %1").arg(QString::fromStdString(o.reason));
}

// The sample of a track at time t: the last one at or before t.
const io::TrajectorySample& sampleAt(const std::vector<io::TrajectorySample>& s, double t) {
  const auto it = std::upper_bound(s.begin(), s.end(), t, [](double v, const auto& x) { return v < x.t; });
  return it == s.begin() ? s.front() : *(it - 1);
}

}  // namespace

LearningPanel::LearningPanel(const PanelContext& context, const std::string& task, QWidget* parent)
    : QWidget(parent),
      context_(context),
      task_(skill::loadTaskNamed(task)),
      overlay_(std::make_unique<OverlayLayer>(context.overlay, "learning_preview")) {
  for (const model::Track& t : context_.setup.tracks) kinematics_.emplace(t.id, t.kinematics());
  buildUi();
  task_edit_->setText(QString::fromStdString(task));
  refresh();
}

LearningPanel::~LearningPanel() {
  delete job_;  // cancels and joins the worker while the panel is whole
}

void LearningPanel::buildUi() {
  auto* layout = new QVBoxLayout(this);
  task_edit_ = new QLineEdit;
  layout->addLayout(taskRow(this, task_edit_, [this](const QString& task) { setTask(task.toStdString()); }));
  buildTables();
  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(trajectories_);
  split->addWidget(timelineBox());
  split->addWidget(primitives_);
  split->addWidget(features_);
  split->setCollapsible(1, false);
  layout->addWidget(split, 1);
  layout->addLayout(buttonRow());
  // Teach-In: the shown recording on the robots, through the planner's checks (docs/gui-panels.md).
  robots_ = new RobotExecutionBar(context_, [this](std::string& why) { return replayPlan(why); });
  layout->addWidget(robots_);
  hints_label_ = new QLabel;
  hints_label_->setWordWrap(true);
  layout->addWidget(hints_label_);
  status_ = new QLabel;
  status_->setObjectName("learn_status");
  status_->setWordWrap(true);
  layout->addWidget(status_);

  replay_timer_ = new QTimer(this);
  replay_timer_->setInterval(40);
  connect(replay_timer_, &QTimer::timeout, this, [this] { replayStep(); });
}

// The store's trajectories, the primitives of the shown one and the features of the selected primitives.
void LearningPanel::buildTables() {
  trajectories_ = table({tr("id"), tr("name"), tr("rows"), tr("recorded")});
  trajectories_->setObjectName("trajectories");
  connect(trajectories_->selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] {
    const std::vector<storage::Id> ids = selectedTrajectories();
    if (!ids.empty() && ids.front() != shown_) showRecording(ids.front());
  });
  primitives_ = table({tr("track"), tr("tasklet"), tr("type"), tr("t0 [s]"), tr("t1 [s]"), tr("end")});
  primitives_->setObjectName("primitives");
  connect(primitives_->selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] {
    QStringList text;
    for (int row : selectedRows(primitives_))
      text << primitives_->item(row, 1)->text() + ": " + primitives_->item(row, 0)->data(Qt::UserRole).toString();
    features_->setPlainText(text.join("\n\n"));
    redrawOverlay();
  });
  features_ = new QPlainTextEdit;
  features_->setReadOnly(true);
  features_->setPlaceholderText(tr("features of the selected primitives"));
}

// The decomposition timeline, why the learning refused, and the detail of the timeline's pointed-at bar.
QWidget* LearningPanel::timelineBox() {
  auto* box = new QWidget;
  auto* box_layout = new QVBoxLayout(box);
  box_layout->setContentsMargins(0, 0, 0, 0);
  timeline_ = new DecompositionTimeline;
  timeline_->setObjectName("decomposition_timeline");
  why_ = new QLabel;
  why_->setObjectName("learn_why");
  why_->setWordWrap(true);
  why_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  timeline_detail_ = new QLabel;
  timeline_detail_->setObjectName("timeline_detail");
  timeline_detail_->setWordWrap(true);
  timeline_detail_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  timeline_->on_explain = [this](const QString& text) { timeline_detail_->setText(text); };
  for (QWidget* w : std::initializer_list<QWidget*>{timeline_, why_, timeline_detail_}) box_layout->addWidget(w);
  box_layout->addStretch();
  return box;
}

QHBoxLayout* LearningPanel::buttonRow() {
  auto* buttons = new QHBoxLayout;
  auto* refresh_button = new QPushButton(tr("Refresh"));
  connect(refresh_button, &QPushButton::clicked, this, [this] { refresh(); });
  auto* replay_button = new QPushButton(tr("Replay"));
  connect(replay_button, &QPushButton::clicked, this, [this] { replaying() ? stopReplay() : replay(); });
  auto* learn_button = new QPushButton(tr("Get Primitives"));
  learn_button->setObjectName("get_primitives");
  connect(learn_button, &QPushButton::clicked, this, [this] { getPrimitives(); });
  auto* hints = new QCheckBox(tr("Display hints"));
  connect(hints, &QCheckBox::toggled, this, [this](bool on) { displayHints(on); });
  for (QWidget* w : std::initializer_list<QWidget*>{refresh_button, replay_button, learn_button, hints})
    buttons->addWidget(w);
  buttons->addStretch();
  return buttons;
}

void LearningPanel::refresh() {
  const std::vector<storage::Id> keep = selectedTrajectories();
  trajectories_->setRowCount(0);
  for (const storage::TrajectoryInfo& t : context_.store.listTrajectories()) {
    const int row = trajectories_->rowCount();
    trajectories_->insertRow(row);
    trajectories_->setItem(row, 0, cell(QString::number(t.id), QVariant::fromValue<qlonglong>(t.id)));
    trajectories_->setItem(row, 1, cell(QString::fromStdString(t.name)));
    trajectories_->setItem(row, 2, cell(QString::number(t.rows)));
    trajectories_->setItem(
        row, 3, cell(QDateTime::fromMSecsSinceEpoch(static_cast<qint64>(t.created * 1000.0)).toString(Qt::ISODate)));
  }
  selectTrajectories(keep);
}

void LearningPanel::setTask(const std::string& name_or_path) {
  task_ = skill::loadTaskNamed(name_or_path);
  results_.clear();
  primitives_->setRowCount(0);
  showTimeline();
  if (shown_) showRecording(*shown_);  // the spline follows the task's thresholds
}

void LearningPanel::selectTrajectories(const std::vector<storage::Id>& ids) {
  trajectories_->clearSelection();
  for (int row = 0; row < trajectories_->rowCount(); ++row) {
    const storage::Id id = trajectories_->item(row, 0)->data(Qt::UserRole).toLongLong();
    if (std::find(ids.begin(), ids.end(), id) != ids.end())
      trajectories_->selectionModel()->select(trajectories_->model()->index(row, 0),
                                              QItemSelectionModel::Select | QItemSelectionModel::Rows);
  }
}

std::vector<storage::Id> LearningPanel::selectedTrajectories() const {
  std::vector<storage::Id> ids;
  for (int row : selectedRows(trajectories_))
    ids.push_back(trajectories_->item(row, 0)->data(Qt::UserRole).toLongLong());
  return ids;
}

void LearningPanel::showRecording(storage::Id id) {
  stopReplay();
  recording_ = context_.store.loadTrajectory(id);
  signals_.clear();
  for (const auto& [track, samples] : recording_.tracks)
    signals_.emplace(track, skill::resampleTrack(track, samples, task_.thresholds));
  shown_ = id;
  showPrimitives(id);
  showTimeline();
  redrawOverlay();
}

void LearningPanel::showPrimitives(storage::Id id) {
  primitives_->setRowCount(0);
  const auto it = results_.find(id);
  if (it == results_.end()) return;
  const skill::LearnOutcome& o = it->second.outcome;
  for (std::size_t i = 0; i < o.decomposition.primitives.size(); ++i) {
    const skill::PrimitiveSpan& p = o.decomposition.primitives[i];
    const int row = primitives_->rowCount();
    primitives_->insertRow(row);
    primitives_->setItem(row, 0, cell(QString::number(p.id.track), QString::fromStdString(o.features[i].dump(1))));
    primitives_->setItem(row, 1, cell(QString::fromStdString(p.id.str())));
    primitives_->setItem(row, 2, cell(QString::fromLatin1(skill::toString(p.type))));
    primitives_->setItem(row, 3, cell(QString::number(p.t0, 'f', 2)));
    primitives_->setItem(row, 4, cell(QString::number(p.t1, 'f', 2)));
    primitives_->setItem(row, 5, cell(QString::fromLatin1(skill::toString(p.end))));
  }
}

void LearningPanel::showTimeline() {
  const auto it = shown_ ? results_.find(*shown_) : results_.end();
  const skill::LearnOutcome* outcome = it != results_.end() ? &it->second.outcome : nullptr;
  const auto [t0, t1] = timeRange(recording_);
  timeline_->setModel(timelineModel(task_, outcome, t0, t1));
  why_->setText(outcome ? summary(*outcome) : QString());
  why_->setStyleSheet(outcome && !outcome->accepted ? "color: #c00000; font-weight: bold" : "color: #006a2a");
  timeline_detail_->setText(outcome ? tr("hover or click a mark on the time line for its figures") : QString());
}

QString LearningPanel::whyText() const { return why_->text(); }

QString LearningPanel::timelineDetail() const { return timeline_detail_->text(); }

void LearningPanel::redrawOverlay() {
  std::vector<OverlayLine> lines;
  std::vector<OverlayMarker> markers;
  const LearnResult* result = nullptr;
  if (shown_ && results_.count(*shown_)) result = &results_.at(*shown_);
  for (const auto& [track, s] : signals_)
    if (s.size() > 1) lines.push_back({spline(track, s.t.front(), s.t.back()), toSbColor(track)});
  // Selected primitives: their stretch of the spline in white, over the track's line.
  if (result)
    for (int row : selectedRows(primitives_)) {
      const skill::PrimitiveSpan& p = result->outcome.decomposition.primitives.at(static_cast<std::size_t>(row));
      if (signals_.count(p.id.track)) lines.push_back({spline(p.id.track, p.t0, p.t1), SbColor(1.0f, 1.0f, 1.0f)});
    }
  QStringList hint_lines;
  if (hints_ && result) {
    for (const auto& [track, events] : result->events) {
      const auto t = recording_.tracks.find(track);
      for (const skill::Event& e : events) {
        hint_lines << tr("track %1: %2").arg(track).arg(QString::fromStdString(e.str()));
        if (t != recording_.tracks.end())
          markers.push_back({sampleAt(t->second, e.t).position, SbColor(1.0f, 0.0f, 1.0f), 2.0f});
      }
    }
  }
  hints_label_->setText(hint_lines.join("; "));
  overlay_->show(lines, markers);
}

std::vector<kinematics::Vector3> LearningPanel::spline(int track, double t0, double t1) const {
  const skill::Signal& s = signals_.at(track);
  std::vector<double> keep;
  if (shown_ && results_.count(*shown_)) {
    const auto events = results_.at(*shown_).events.find(track);
    if (events != results_.at(*shown_).events.end())
      for (const skill::Event& e : events->second) keep.push_back(e.t);
  }
  const int n = std::max(2, static_cast<int>((t1 - t0) / 0.02) + 1);  // a vertex every 20 ms
  return skill::smoothPath(s, t0, t1, keep, n);
}

BackgroundTask* LearningPanel::getPrimitives() {
  const std::vector<storage::Id> ids = selectedTrajectories();
  if (ids.empty() || job_) return nullptr;
  // The store is read here, on the GUI thread; the thread only computes.
  auto inputs = std::make_shared<std::vector<std::pair<storage::Id, io::Recording>>>();
  for (storage::Id id : ids) inputs->emplace_back(id, context_.store.loadTrajectory(id));
  auto out = std::make_shared<std::vector<LearnResult>>();
  status_->setText(
      tr("learning %1 demonstrations against %2 ...").arg(ids.size()).arg(QString::fromStdString(task_.name)));
  job_ = new BackgroundTask(this, tr("Learning primitives"), [task = task_, inputs, out](TaskProgress& progress) {
    for (std::size_t i = 0; i < inputs->size() && !progress.cancelled(); ++i) {
      LearnResult r;
      r.trajectory = (*inputs)[i].first;
      r.outcome = skill::learnDemonstration(task, (*inputs)[i].second);
      if (r.outcome.prepared_ok) r.events = r.outcome.prepared.events;
      out->push_back(std::move(r));
      progress.setFraction(static_cast<double>(i + 1) / static_cast<double>(inputs->size()));
    }
  });
  connect(job_, &BackgroundTask::finished, this, [this, out](BackgroundTask::Outcome outcome) {
    const QString error = job_->error();
    job_->deleteLater();
    job_ = nullptr;
    learned(outcome == BackgroundTask::Outcome::Cancelled, out);
    if (outcome == BackgroundTask::Outcome::Failed)
      status_->setText(status_->text() + "\n" + tr("learning failed: %1").arg(error));
  });
  job_->start();
  return job_;
}

void LearningPanel::learned(bool cancelled, const std::shared_ptr<std::vector<LearnResult>>& out) {
  QStringList lines;
  for (LearnResult& r : *out) {
    if (r.outcome.accepted) {
      try {
        r.demonstration = skill::KnowledgeBase(context_.store).save(task_, r.trajectory, r.outcome);
      } catch (const std::exception& e) {
        lines << tr("#%1: not saved: %2").arg(r.trajectory).arg(QString::fromStdString(e.what()));
      }
      lines << tr("#%1: %2 primitives").arg(r.trajectory).arg(r.outcome.decomposition.primitives.size());
    } else {
      lines << tr("#%1 rejected: %2").arg(r.trajectory).arg(QString::fromStdString(r.outcome.reason));
    }
    results_[r.trajectory] = std::move(r);
  }
  if (cancelled) lines << tr("cancelled after %1").arg(out->size());
  status_->setText(lines.join("\n"));
  context_.say(lines.join("; ").toStdString());
  if (shown_) showPrimitives(*shown_);
  showTimeline();
  redrawOverlay();
}

void LearningPanel::selectPrimitives(const std::vector<int>& rows) {
  primitives_->clearSelection();
  for (int row : rows)
    primitives_->selectionModel()->select(primitives_->model()->index(row, 0),
                                          QItemSelectionModel::Select | QItemSelectionModel::Rows);
}

void LearningPanel::displayHints(bool on) {
  hints_ = on;
  redrawOverlay();
}

QString LearningPanel::hintsText() const { return hints_label_->text(); }

void LearningPanel::replay() {
  if (recording_.empty()) return;
  replay_t_ = 1e300;
  for (const auto& [track, s] : recording_.tracks) replay_t_ = std::min(replay_t_, s.front().t);
  replay_joints_.clear();
  for (const model::Track& t : context_.setup.tracks) replay_joints_[t.id] = kinematics::ArmJoints{t.home, {}};
  replay_timer_->start();
}

// The shown recording (its tracks the set-up has) as a linear key-frame program every 20 ms, checked with the
// scene objects of now.
std::optional<trajectory::PlanCheck> LearningPanel::replayPlan(std::string& why) const {
  io::Recording rec;
  for (const auto& [track, samples] : recording_.tracks)
    if (kinematics_.count(track) && samples.size() >= 2) rec.tracks[track] = samples;
  if (rec.empty()) {
    why = "select a trajectory first";
    return std::nullopt;
  }
  try {
    trajectory::PlanCheck check = trajectory::checkRecording(context_.setupWithSceneObjects(), rec);
    if (check.ok()) return check;
    why = check.problems().front();
  } catch (const std::exception& e) {
    why = e.what();
  }
  return std::nullopt;
}

void LearningPanel::stopReplay() {
  if (replay_timer_) replay_timer_->stop();
}

bool LearningPanel::replaying() const { return replay_timer_->isActive(); }

void LearningPanel::replayStep() {
  double end = -1e300;
  for (const auto& [track, samples] : recording_.tracks) {
    end = std::max(end, samples.back().t);
    if (!replay_joints_.count(track)) continue;  // a track the set-up lacks
    const io::TrajectorySample& s = sampleAt(samples, replay_t_);
    const kinematics::Transform tip = kinematics::Pose{s.position, s.orientation}.toTransform();
    const kinematics::ArmSolution sol = kinematics_.at(track).solve(tip, replay_joints_[track]);
    if (sol.ok) replay_joints_[track] = sol.joints;
    context_.showJoints(track, replay_joints_[track]);
  }
  replay_t_ += 0.04;
  if (replay_t_ > end) stopReplay();
}

}  // namespace aramis::gui
