#include "panels/keyframe_editor.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "aramis/model/config_error.hpp"
#include "panels/plot_widget.hpp"

namespace aramis::gui {

namespace {

constexpr double kMinGap_s = 0.01;  // key-frames stay this far apart in time

QDoubleSpinBox* spin(double lo, double hi, double step, int decimals, const QString& suffix) {
  auto* s = new QDoubleSpinBox;
  s->setRange(lo, hi);
  s->setSingleStep(step);
  s->setDecimals(decimals);
  s->setSuffix(suffix);
  return s;
}

}  // namespace

KeyFrameEditor::KeyFrameEditor(const PanelContext& context, const std::string& planning, QWidget* parent)
    : QWidget(parent),
      context_(context),
      checker_(context.setup, trajectory::PlanningConfig::loadNamed(planning)),
      overlay_(std::make_unique<OverlayLayer>(context.overlay, "keyframes_preview")) {
  for (const model::Track& t : context_.setup.tracks) {
    plans_[t.id].track = t.id;
    included_.insert(t.id);
  }
  if (!context_.setup.tracks.empty()) edit_track_ = context_.setup.tracks.front().id;
  buildUi();
  refreshStoredPlans();
  refreshTimeline();
  refreshFields();
}

KeyFrameEditor::~KeyFrameEditor() = default;

void KeyFrameEditor::buildUi() {
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(topRow());
  layout->addLayout(robotsRow());
  timeline_ = new KeyFrameTimeline;
  timeline_->on_selected = [this](std::optional<KeyFrameRef> ref) { select(ref); };
  timeline_->on_moved = [this](const KeyFrameRef& ref, double t) { moveKeyFrame(ref, t); };
  layout->addWidget(timeline_);

  layout->addLayout(editRow());
  layout->addWidget(fieldsBox());
  layout->addWidget(buildFileRow());
  layout->addWidget(buildInsertRow());
  layout->addLayout(runRow());
  // The plan on the robots: checked afresh (Preview) when the button is pressed.
  robots_ = new RobotExecutionBar(context_, [this](std::string& why) -> std::optional<trajectory::PlanCheck> {
    if (preview() && check_ && check_->ok()) return check_;
    why = message_->text().toStdString();
    return std::nullopt;
  });
  layout->addWidget(robots_);

  speed_plot_ = new PlotWidget(tr("t [s]"), tr("tip mm/s"));
  layout->addWidget(speed_plot_, 1);

  play_timer_ = new QTimer(this);
  play_timer_->setInterval(40);
  connect(play_timer_, &QTimer::timeout, this, [this] {
    if (!check_ || play_t_ > check_->times.back()) return play_timer_->stop();
    showAt(play_t_);
    play_t_ += 0.04;
  });
}

// The edited track, its interpolation and its mode.
QHBoxLayout* KeyFrameEditor::topRow() {
  auto* top = new QHBoxLayout;
  track_box_ = new QComboBox;
  for (const model::Track& t : context_.setup.tracks)
    track_box_->addItem(tr("%1 (%2)").arg(t.id).arg(QString::fromStdString(t.name)), t.id);
  connect(track_box_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { setEditTrack(track_box_->itemData(i).toInt()); });
  top->addWidget(new QLabel(tr("Edit track")));
  top->addWidget(track_box_);
  interpolation_box_ = new QComboBox;
  interpolation_box_->addItem(tr("spline"), static_cast<int>(trajectory::Interpolation::Spline));
  interpolation_box_->addItem(tr("linear"), static_cast<int>(trajectory::Interpolation::Linear));
  connect(interpolation_box_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int i) {
    if (!updating_) setInterpolation(static_cast<trajectory::Interpolation>(interpolation_box_->itemData(i).toInt()));
  });
  mode_box_ = new QComboBox;
  mode_box_->addItem(tr("non-stop"), static_cast<int>(trajectory::Mode::NonStop));
  mode_box_->addItem(tr("stop"), static_cast<int>(trajectory::Mode::Stop));
  connect(mode_box_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int i) {
    if (!updating_) setMode(static_cast<trajectory::Mode>(mode_box_->itemData(i).toInt()));
  });
  top->addWidget(new QLabel(tr("Interpolation")));
  top->addWidget(interpolation_box_);
  top->addWidget(new QLabel(tr("Mode")));
  top->addWidget(mode_box_);
  top->addStretch();
  return top;
}

// Which robots the plan drives.
QHBoxLayout* KeyFrameEditor::robotsRow() {
  auto* robots = new QHBoxLayout;
  robots->addWidget(new QLabel(tr("Robots in the plan:")));
  for (const model::Track& t : context_.setup.tracks) {
    auto* box = new QCheckBox(QString::fromStdString(t.name));
    box->setChecked(true);
    connect(box, &QCheckBox::toggled, this, [this, id = t.id](bool on) { setIncluded(id, on); });
    include_boxes_[t.id] = box;
    robots->addWidget(box);
  }
  robots->addStretch();
  return robots;
}

// "at [time] [Add key-frame] [Delete]".
QHBoxLayout* KeyFrameEditor::editRow() {
  auto* edit = new QHBoxLayout;
  new_time_ = spin(-1e4, 1e4, 0.5, 3, tr(" s"));
  new_time_->setObjectName("new_time");
  auto* add = new QPushButton(tr("Add key-frame"));
  add->setObjectName("add_keyframe");
  connect(add, &QPushButton::clicked, this,
          [this] { guarded(this, tr("Add key-frame"), [this] { addKeyFrame(new_time_->value()); }); });
  auto* del = new QPushButton(tr("Delete"));
  del->setObjectName("delete_keyframe");
  connect(del, &QPushButton::clicked, this, [this] {
    if (selection_) deleteKeyFrame(*selection_);
  });
  edit->addWidget(new QLabel(tr("at")));
  edit->addWidget(new_time_);
  edit->addWidget(add);
  edit->addWidget(del);
  edit->addStretch();
  return edit;
}

// The selected key-frame's time, position and grip.
QGroupBox* KeyFrameEditor::fieldsBox() {
  auto* fields = new QGroupBox(tr("Selected key-frame"));
  auto* form = new QHBoxLayout(fields);
  kf_time_ = spin(-1e4, 1e4, 0.1, 3, tr(" s"));
  form->addWidget(new QLabel(tr("t")));
  form->addWidget(kf_time_);
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    kf_pos_[i] = spin(-5000.0, 5000.0, 1.0, 2, tr(" mm"));
    form->addWidget(new QLabel(QString::fromLatin1(axes[i])));
    form->addWidget(kf_pos_[i]);
  }
  kf_grip_ = spin(0.0, 1.0, 1.0, 2, QString());
  form->addWidget(new QLabel(tr("grip")));
  form->addWidget(kf_grip_);
  for (QDoubleSpinBox* s : {kf_time_, kf_pos_[0], kf_pos_[1], kf_pos_[2], kf_grip_})
    connect(s, &QDoubleSpinBox::editingFinished, this, [this] { applyFields(); });
  return fields;
}

// Preview, Play and the planner's message.
QHBoxLayout* KeyFrameEditor::runRow() {
  auto* run = new QHBoxLayout;
  auto* preview_button = new QPushButton(tr("Preview"));
  preview_button->setObjectName("preview");
  connect(preview_button, &QPushButton::clicked, this, [this] { preview(); });
  auto* play_button = new QPushButton(tr("Play"));
  connect(play_button, &QPushButton::clicked, this, [this] { play(); });
  run->addWidget(preview_button);
  run->addWidget(play_button);
  message_ = new QLabel;
  message_->setObjectName("check_message");
  message_->setWordWrap(true);
  run->addWidget(message_, 1);
  return run;
}

QWidget* KeyFrameEditor::buildFileRow() {
  auto* row = new QWidget;
  auto* l = new QHBoxLayout(row);
  l->setContentsMargins(0, 0, 0, 0);
  auto* save_button = new QPushButton(tr("Save..."));
  connect(save_button, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Save key-frames"), {}, tr("Key-frames (*.json)"));
    if (!f.isEmpty()) guarded(this, tr("Save"), [&] { save(f.toStdString()); });
  });
  auto* load_button = new QPushButton(tr("Load..."));
  connect(load_button, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Load key-frames"), {}, tr("Key-frames (*.json)"));
    if (!f.isEmpty()) guarded(this, tr("Load"), [&] { load(f.toStdString()); });
  });
  auto* store_button = new QPushButton(tr("Save to store..."));
  connect(store_button, &QPushButton::clicked, this, [this] {
    const QString name = QInputDialog::getText(this, tr("Save to store"), tr("Plan name"));
    if (!name.isEmpty()) guarded(this, tr("Save to store"), [&] { saveToStore(name.toStdString()); });
  });
  l->addWidget(save_button);
  l->addWidget(load_button);
  l->addWidget(store_button);
  l->addStretch();
  return row;
}

QWidget* KeyFrameEditor::buildInsertRow() {
  auto* box = new QGroupBox(tr("Insert a stored part"));
  auto* l = new QHBoxLayout(box);
  stored_box_ = new QComboBox;
  insert_from_ = spin(-1e4, 1e4, 0.5, 2, tr(" s"));
  insert_to_ = spin(-1e4, 1e4, 0.5, 2, tr(" s"));
  insert_to_->setValue(10.0);
  insert_at_ = spin(-1e4, 1e4, 0.5, 2, tr(" s"));
  insert_gap_ = spin(0.0, 1e4, 0.5, 2, tr(" s"));
  insert_gap_->setValue(1.0);
  auto* insert = new QPushButton(tr("Insert"));
  connect(insert, &QPushButton::clicked, this, [this] {
    if (stored_box_->currentIndex() < 0) return;
    guarded(this, tr("Insert"), [this] {
      insertFromStore(stored_box_->currentData().toLongLong(), insert_from_->value(), insert_to_->value(),
                      insert_at_->value(), insert_gap_->value());
    });
  });
  l->addWidget(stored_box_, 1);
  for (auto [label, s] : {std::pair{tr("from"), insert_from_}, std::pair{tr("to"), insert_to_},
                          std::pair{tr("at"), insert_at_}, std::pair{tr("gap"), insert_gap_}}) {
    l->addWidget(new QLabel(label));
    l->addWidget(s);
  }
  l->addWidget(insert);
  return box;
}

trajectory::KeyFramePlan& KeyFrameEditor::editPlan() { return plans_.at(edit_track_); }

void KeyFrameEditor::setEditTrack(int track) {
  context_.setup.track(track);  // ConfigError for a track the set-up lacks
  edit_track_ = track;
  const int i = track_box_->findData(track);
  if (i != track_box_->currentIndex()) track_box_->setCurrentIndex(i);
  refreshFields();
}

void KeyFrameEditor::setIncluded(int track, bool on) {
  if (on)
    included_.insert(track);
  else
    included_.erase(track);
  QCheckBox* box = include_boxes_.at(track);
  if (box->isChecked() != on) box->setChecked(on);
  if (selection_ && !included(selection_->track)) selection_.reset();
  refreshTimeline();
}

void KeyFrameEditor::setInterpolation(trajectory::Interpolation interpolation) {
  editPlan().interpolation = interpolation;
  refreshFields();
}

void KeyFrameEditor::setMode(trajectory::Mode mode) {
  editPlan().mode = mode;
  refreshFields();
}

std::size_t KeyFrameEditor::addKeyFrame(double t_s) {
  trajectory::KeyFrame kf;
  kf.t = t_s;
  kf.pose = context_.tipOf(edit_track_);
  kf.grip = kf_grip_->value();
  return addKeyFrame(edit_track_, kf);
}

std::size_t KeyFrameEditor::addKeyFrame(int track, const trajectory::KeyFrame& keyframe) {
  std::vector<trajectory::KeyFrame>& kfs = plans_.at(track).keyframes;
  const auto same =
      std::find_if(kfs.begin(), kfs.end(), [&](const auto& k) { return std::abs(k.t - keyframe.t) < 1e-3; });
  std::size_t index = 0;
  if (same != kfs.end()) {
    *same = keyframe;
    index = static_cast<std::size_t>(same - kfs.begin());
  } else {
    const auto at =
        std::upper_bound(kfs.begin(), kfs.end(), keyframe.t, [](double t, const auto& k) { return t < k.t; });
    index = static_cast<std::size_t>(kfs.insert(at, keyframe) - kfs.begin());
  }
  check_.reset();
  new_time_->setValue(keyframe.t + 1.0);
  select(KeyFrameRef{track, index});
  return index;
}

void KeyFrameEditor::deleteKeyFrame(const KeyFrameRef& ref) {
  std::vector<trajectory::KeyFrame>& kfs = plans_.at(ref.track).keyframes;
  if (ref.index >= kfs.size()) return;
  kfs.erase(kfs.begin() + static_cast<std::ptrdiff_t>(ref.index));
  check_.reset();
  select(std::nullopt);
}

double KeyFrameEditor::moveKeyFrame(const KeyFrameRef& ref, double t_s) {
  std::vector<trajectory::KeyFrame>& kfs = plans_.at(ref.track).keyframes;
  double lo = -1e300, hi = 1e300;
  if (ref.index > 0) lo = kfs[ref.index - 1].t + kMinGap_s;
  if (ref.index + 1 < kfs.size()) hi = kfs[ref.index + 1].t - kMinGap_s;
  kfs.at(ref.index).t = std::clamp(std::round(t_s * 1000.0) / 1000.0, lo, hi);
  check_.reset();
  refreshTimeline();
  refreshFields();
  return kfs[ref.index].t;
}

void KeyFrameEditor::select(std::optional<KeyFrameRef> ref) {
  selection_ = ref;
  if (ref && ref->track != edit_track_) setEditTrack(ref->track);
  refreshTimeline();
  refreshFields();
}

trajectory::KeyFrameProgram KeyFrameEditor::program() const {
  trajectory::KeyFrameProgram p;
  for (const auto& [track, plan] : plans_)
    if (included(track) && !plan.keyframes.empty()) p.plans.push_back(plan);
  return p;
}

void KeyFrameEditor::refreshTimeline() {
  std::vector<int> rows(included_.begin(), included_.end());
  timeline_->setPlans(&plans_, rows);
  timeline_->setSelection(selection_);
}

void KeyFrameEditor::refreshFields() {
  updating_ = true;
  const trajectory::KeyFramePlan& plan = plans_.at(edit_track_);
  interpolation_box_->setCurrentIndex(interpolation_box_->findData(static_cast<int>(plan.interpolation)));
  mode_box_->setCurrentIndex(mode_box_->findData(static_cast<int>(plan.mode)));
  const bool has = selection_ && selection_->index < plans_.at(selection_->track).keyframes.size();
  for (QDoubleSpinBox* s : {kf_time_, kf_pos_[0], kf_pos_[1], kf_pos_[2]}) s->setEnabled(has);
  if (has) {
    const trajectory::KeyFrame& k = plans_.at(selection_->track).keyframes[selection_->index];
    kf_time_->setValue(k.t);
    for (int i = 0; i < 3; ++i) kf_pos_[i]->setValue(k.pose.position_mm[i]);
    kf_grip_->setValue(k.grip);
  }
  updating_ = false;
}

void KeyFrameEditor::applyFields() {
  if (updating_ || !selection_) return;
  trajectory::KeyFrame& k = plans_.at(selection_->track).keyframes.at(selection_->index);
  for (int i = 0; i < 3; ++i) k.pose.position_mm[i] = kf_pos_[i]->value();
  k.grip = kf_grip_->value();
  check_.reset();
  if (std::abs(kf_time_->value() - k.t) > 1e-9) moveKeyFrame(*selection_, kf_time_->value());
}

void KeyFrameEditor::save(const std::filesystem::path& file) const {
  const trajectory::KeyFrameProgram p = program();
  for (const trajectory::KeyFramePlan& plan : p.plans) plan.validate("track " + std::to_string(plan.track));
  trajectory::saveKeyFrames(file, p);
}

void KeyFrameEditor::load(const std::filesystem::path& file) {
  const trajectory::KeyFrameProgram p = trajectory::loadKeyFrames(file);  // all or nothing
  for (const trajectory::KeyFramePlan& plan : p.plans) context_.setup.track(plan.track);
  for (const trajectory::KeyFramePlan& plan : p.plans) {
    plans_[plan.track] = plan;
    setIncluded(plan.track, true);
  }
  check_.reset();
  selection_.reset();
  if (!p.plans.empty()) setEditTrack(p.plans.front().track);
  refreshTimeline();
  context_.say("loaded " + file.string());
}

storage::Id KeyFrameEditor::saveToStore(const std::string& name) {
  const trajectory::KeyFrameProgram p = program();
  if (p.plans.empty()) throw model::ConfigError("the plan has no key-frames to store");
  for (const trajectory::KeyFramePlan& plan : p.plans) plan.validate("track " + std::to_string(plan.track));
  const int track = p.plans.size() == 1 ? p.plans.front().track : 0;  // 0: several tracks (keyframes_command)
  const storage::Id id = context_.store.saveKeyframePlan(name, track, trajectory::keyFramesJson(p));
  refreshStoredPlans();
  return id;
}

void KeyFrameEditor::refreshStoredPlans() {
  stored_box_->clear();
  for (const storage::KeyFramePlanRecord& r : context_.store.listKeyframePlans())
    stored_box_->addItem(tr("#%1 %2 (track %3)").arg(r.id).arg(QString::fromStdString(r.name)).arg(r.track),
                         QVariant::fromValue<qlonglong>(r.id));
}

void KeyFrameEditor::insertFromStore(storage::Id plan, double from_s, double to_s, double at_s, double gap_s) {
  const storage::KeyFramePlanRecord rec = context_.store.loadKeyframePlan(plan);
  const trajectory::KeyFrameProgram stored =
      trajectory::parseKeyFrames(rec.json, "stored plan " + std::to_string(plan));
  const trajectory::KeyFramePlan* part = stored.plan(edit_track_);
  if (!part) part = &stored.plans.front();
  trajectory::KeyFramePlan into = editPlan();
  trajectory::KeyFramePlan result;
  if (into.keyframes.empty()) {
    // Nothing to insert into: the part itself, moved to at_s, in this track's settings.
    result = into;
    for (const trajectory::KeyFrame& k : part->keyframes)
      if (k.t >= from_s - 1e-9 && k.t <= to_s + 1e-9) {
        result.keyframes.push_back(k);
        result.keyframes.back().t += at_s - from_s;
      }
    result.validate("insert");
  } else {
    result = trajectory::insertPart(into, *part, from_s, to_s, at_s, gap_s);
  }
  result.track = edit_track_;
  editPlan() = result;
  check_.reset();
  selection_.reset();
  refreshTimeline();
  refreshFields();
}

void KeyFrameEditor::syncSceneObjects() {
  const collision::SceneObjects* objects = context_.sceneObjects();
  const std::uint64_t revision = objects == nullptr ? 0 : objects->revision();
  if (revision == scene_revision_) return;
  checker_ = trajectory::PlanChecker(context_.setupWithSceneObjects(), checker_.config());
  scene_revision_ = revision;
}

bool KeyFrameEditor::preview() {
  const trajectory::KeyFrameProgram p = program();
  if (p.plans.empty()) {
    report(tr("no key-frames in the included tracks"), true);
    return false;
  }
  try {
    syncSceneObjects();
    check_ = checker_.check(p);
  } catch (const std::exception& e) {
    check_.reset();
    overlay_->clear();
    report(QString::fromStdString(e.what()), true);
    return false;
  }
  showPaths(*check_);
  plotSpeeds(*check_);
  if (!check_->ok()) {
    QStringList lines;
    for (const std::string& s : check_->problems()) lines << QString::fromStdString(s);
    report(lines.join('\n'), true);
  } else {
    report(tr("ok: %1 tracks, %2 s, %3 samples every %4 ms")
               .arg(p.plans.size())
               .arg(check_->duration(), 0, 'f', 2)
               .arg(check_->times.size())
               .arg(check_->cycle_s * 1000.0, 0, 'g', 3),
           false);
  }
  showAt(check_->times.front());
  return check_->ok();
}

void KeyFrameEditor::report(const QString& text, bool problem) {
  message_->setText(text);
  message_->setStyleSheet(problem ? "color: #b00000" : "color: #006000");
  context_.say(text.toStdString());
}

QString KeyFrameEditor::message() const { return message_->text(); }

void KeyFrameEditor::showPaths(const trajectory::PlanCheck& check) {
  std::vector<OverlayLine> lines;
  std::vector<OverlayMarker> markers;
  for (const trajectory::TrackSamples& ts : check.tracks) {
    if (!ts.planned) continue;
    OverlayLine line;
    line.color = toSbColor(ts.track);
    for (const trajectory::PoseSample& s : ts.poses) line.points.push_back(s.position_mm);
    lines.push_back(std::move(line));
    for (const trajectory::KeyFrame& k : plans_.at(ts.track).keyframes)
      markers.push_back({k.pose.position_mm, toSbColor(ts.track), 1.5f});
  }
  overlay_->show(lines, markers);
}

void KeyFrameEditor::plotSpeeds(const trajectory::PlanCheck& check) {
  std::vector<PlotSeries> series;
  for (const trajectory::TrackSamples& ts : check.tracks) {
    if (!ts.planned) continue;
    PlotSeries s{tr("track %1").arg(ts.track), trackColor(ts.track), {}, {}};
    for (const trajectory::PoseSample& p : ts.poses) {
      s.x.push_back(p.t);
      s.y.push_back(p.velocity_mm_s.norm());
    }
    series.push_back(std::move(s));
  }
  speed_plot_->setSeries(std::move(series));
  speed_plot_->setLimits({{tr("tip limit"), checker_.config().tip_speed_max_mm_s}});
}

void KeyFrameEditor::showAt(double t_s) {
  if (!check_ || check_->times.empty()) return;
  const auto it = std::lower_bound(check_->times.begin(), check_->times.end(), t_s);
  const std::size_t i = std::min(static_cast<std::size_t>(it - check_->times.begin()), check_->times.size() - 1);
  for (const trajectory::TrackSamples& ts : check_->tracks)
    if (i < ts.joints.size()) context_.showJoints(ts.track, ts.joints[i]);
  timeline_->setCursor(check_->times[i]);
}

void KeyFrameEditor::play() {
  if (!check_ && !preview() && !check_) return;
  play_t_ = check_->times.front();
  play_timer_->start();
}

bool KeyFrameEditor::playing() const { return play_timer_->isActive(); }

}  // namespace aramis::gui
