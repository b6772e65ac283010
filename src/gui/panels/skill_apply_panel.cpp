#include "panels/skill_apply_panel.hpp"

#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <atomic>
#include <stdexcept>

#include "aramis/io/trajectory_csv.hpp"
#include "aramis/skill/knowledge_base.hpp"
#include "aramis/trajectory/recorded_plan.hpp"

namespace aramis::gui {

namespace {

constexpr int kPlayPeriodMs = 40;
constexpr double kPathStepS = 0.01;  // overlay vertex spacing along the instantiated paths

QTableWidgetItem* readOnlyCell(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  return item;
}

// The sample of a track at time t: the last one at or before t.
const io::TrajectorySample& sampleAtOrBefore(const std::vector<io::TrajectorySample>& s, double t) {
  const auto it = std::upper_bound(s.begin(), s.end(), t, [](double v, const auto& x) { return v < x.t; });
  return it == s.begin() ? s.front() : *(it - 1);
}

// Thrown by the virtual-obstacle back end when the user cancelled: the instantiation stops between its maps.
struct CancelledApply : std::runtime_error {
  CancelledApply() : std::runtime_error("cancelled") {}
};

// The CPU back end, counting the maps (progress) and giving up when cancelled.
skill::VobsBackend progressBackend(TaskProgress& progress, int maps, int threads) {
  auto done = std::make_shared<std::atomic<int>>(0);
  const skill::VobsBackend cpu = skill::cpuVobsBackend(threads);
  return [&progress, maps, done, cpu](const fluid::VirtualObstacleProblem& p) {
    if (progress.cancelled()) throw CancelledApply();
    fluid::SampleMap samples = cpu(p);
    const int n = done->fetch_add(1, std::memory_order_relaxed) + 1;
    progress.setFraction(static_cast<double>(n) / static_cast<double>(maps + 1));
    if (progress.cancelled()) throw CancelledApply();
    return samples;
  };
}

int count2d(const skill::Task& task) {
  int n = 0;
  for (const skill::TrackDef& t : task.tracks)
    for (const skill::TaskletDef& d : t.tasklets) n += d.type == skill::TaskletType::k2d ? 1 : 0;
  return n;
}

}  // namespace

SkillApplyPanel::SkillApplyPanel(const PanelContext& context, const std::string& task, QWidget* parent)
    : QWidget(parent),
      context_(context),
      task_(skill::loadTaskNamed(task)),
      overlay_(std::make_unique<OverlayLayer>(context.overlay, "skill_apply")) {
  buildUi();
  task_edit_->setText(QString::fromStdString(task));
  refresh();
}

SkillApplyPanel::~SkillApplyPanel() {
  delete job_;  // cancels and joins the worker while the panel is whole
}

void SkillApplyPanel::buildUi() {
  auto* layout = new QVBoxLayout(this);
  task_edit_ = new QLineEdit;
  task_edit_->setObjectName("apply_task");
  layout->addLayout(taskRow(this, task_edit_, [this](const QString& task) { setTask(task.toStdString()); }));
  knowledge_label_ = new QLabel;
  knowledge_label_->setObjectName("apply_knowledge");
  layout->addWidget(knowledge_label_);
  layout->addLayout(sceneRow());
  scene_label_ = new QLabel(tr("no scene"));
  scene_label_->setWordWrap(true);
  layout->addWidget(scene_label_);
  layout->addLayout(runRow());
  buildResults(layout);
  play_timer_ = new QTimer(this);
  play_timer_->setInterval(kPlayPeriodMs);
  connect(play_timer_, &QTimer::timeout, this, [this] { playStep(); });
}

// "Scene [SCENE.json] [Load scene...] [Scene from set-up]".
QHBoxLayout* SkillApplyPanel::sceneRow() {
  auto* row = new QHBoxLayout;
  scene_edit_ = new QLineEdit;
  scene_edit_->setObjectName("apply_scene");
  scene_edit_->setPlaceholderText(tr("SCENE.json (docs/formats/scene.md)"));
  auto* load_button = new QPushButton(tr("Load scene..."));
  connect(load_button, &QPushButton::clicked, this, [this] {
    QString file = scene_edit_->text();
    if (file.isEmpty()) file = QFileDialog::getOpenFileName(this, tr("Scene"), {}, tr("Scenes (*.json)"));
    if (!file.isEmpty()) guarded(this, tr("Scene"), [&] { loadScene(file.toStdString()); });
  });
  auto* setup_button = new QPushButton(tr("Scene from set-up"));
  setup_button->setObjectName("scene_from_setup");
  connect(setup_button, &QPushButton::clicked, this, [this] { sceneFromSetup(); });
  row->addWidget(new QLabel(tr("Scene")));
  row->addWidget(scene_edit_, 1);
  row->addWidget(load_button);
  row->addWidget(setup_button);
  return row;
}

// Apply, Cancel, the progress, Preview and Save skill.
QHBoxLayout* SkillApplyPanel::runRow() {
  auto* row = new QHBoxLayout;
  apply_button_ = new QPushButton(tr("Apply skill"));
  apply_button_->setObjectName("apply_skill");
  connect(apply_button_, &QPushButton::clicked, this, [this] { apply(); });
  cancel_button_ = new QPushButton(tr("Cancel"));
  cancel_button_->setObjectName("apply_cancel");
  cancel_button_->setEnabled(false);
  connect(cancel_button_, &QPushButton::clicked, this, [this] { cancel(); });
  progress_ = new QProgressBar;
  progress_->setRange(0, TaskProgress::kSteps);
  progress_->setValue(0);
  auto* play_button = new QPushButton(tr("Preview"));
  play_button->setObjectName("apply_preview");
  connect(play_button, &QPushButton::clicked, this, [this] { playing() ? stopPlay() : play(); });
  auto* save_button = new QPushButton(tr("Save skill..."));
  connect(save_button, &QPushButton::clicked, this, [this] {
    const QString file = QFileDialog::getSaveFileName(this, tr("Save skill"), {}, tr("Trajectories (*.csv)"));
    if (!file.isEmpty()) saveSkill(file.toStdString());
  });
  for (QWidget* w : std::initializer_list<QWidget*>{apply_button_, cancel_button_, progress_, play_button, save_button})
    row->addWidget(w);
  return row;
}

// The instantiated primitives, the summary and the robots' bar.
void SkillApplyPanel::buildResults(QVBoxLayout* layout) {
  primitives_ = new QTableWidget(0, 5);
  primitives_->setObjectName("apply_primitives");
  primitives_->setHorizontalHeaderLabels({tr("track"), tr("tasklet"), tr("type"), tr("t0 [s]"), tr("t1 [s]")});
  primitives_->horizontalHeader()->setStretchLastSection(true);
  primitives_->verticalHeader()->hide();
  layout->addWidget(primitives_, 1);
  summary_ = new QLabel;
  summary_->setObjectName("apply_summary");
  summary_->setWordWrap(true);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(summary_);
  // The applied skill on the robots: the instantiated tips through the planner's checks with the contacts the
  // instantiation allowed (docs/gui-panels.md "Running on the robots").
  robots_ = new RobotExecutionBar(context_, [this](std::string& why) { return executionPlan(why); });
  layout->addWidget(robots_);
}

void SkillApplyPanel::refresh() {
  try {
    demonstrations_ = skill::KnowledgeBase(context_.store).knowledge(task_).value("demonstrations", 0);
    knowledge_label_->setText(
        tr("knowledge of %1: %2 demonstrations").arg(QString::fromStdString(task_.name)).arg(demonstrations_));
  } catch (const std::exception& e) {  // a store that cannot be read: said, not fatal to the window
    demonstrations_ = 0;
    knowledge_label_->setText(tr("knowledge base not readable: %1").arg(QString::fromStdString(e.what())));
  }
}

void SkillApplyPanel::setTask(const std::string& name_or_path) {
  task_ = skill::loadTaskNamed(name_or_path);
  result_.reset();
  primitives_->setRowCount(0);
  refresh();
  if (scene_ && scene_->file.empty()) sceneFromSetup();  // the task's tracks and grips
  showScene();
}

void SkillApplyPanel::loadScene(const std::filesystem::path& file) {
  scene_ = model::Scene::load(file);
  obstacles_ = scene_->obstacles;
  scene_edit_->setText(QString::fromStdString(file.string()));
  showScene();
}

void SkillApplyPanel::sceneFromSetup() {
  model::Scene s;
  s.setup = context_.setup;
  for (const skill::TrackDef& t : task_.tracks) {
    const auto& tracks = context_.setup.tracks;
    if (std::none_of(tracks.begin(), tracks.end(), [&t](const model::Track& x) { return x.id == t.id; })) continue;
    model::SceneTrackState state;
    state.id = t.id;
    state.basis_T_tip = context_.tipOf(t.id).toTransform();
    state.grip_closed = t.initial_grip != 0;
    s.tracks[t.id] = state;
  }
  if (!s.tracks.empty()) s.thread_end_mm = s.tracks.rbegin()->second.basis_T_tip.translation();
  s.obstacles = obstacles_;
  scene_ = std::move(s);
  showScene();
}

std::optional<model::Scene> SkillApplyPanel::appliedScene() const {
  if (!scene_) return std::nullopt;
  std::optional<model::Scene> s = scene_;
  if (const collision::SceneObjects* objects = context_.sceneObjects()) {
    for (const model::SceneObstacle& o : collision::sceneObstacles(objects->objects())) s->obstacles.push_back(o);
    s->setup = collision::withSceneObjects(std::move(s->setup), objects->objects());
  }
  return s;
}

void SkillApplyPanel::showScene() {
  result_.reset();
  primitives_->setRowCount(0);
  stopPlay();
  std::vector<OverlayMarker> markers;
  if (const std::optional<model::Scene> scene = appliedScene()) {
    for (const auto& [id, state] : scene->tracks)
      markers.push_back({state.basis_T_tip.translation(), toSbColor(id), 2.5f});
    for (const model::SceneObstacle& o : scene->obstacles)
      markers.push_back(
          {o.center_mm, SbColor(0.9f, 0.2f, 0.1f),
           static_cast<float>(o.type == model::SceneObstacle::Type::Sphere ? o.radius_mm
                                                                           : o.boundingHalf().maxCoeff())});
    scene_label_->setText(
        tr("%1: %2 tracks, %3 obstacles")
            .arg(scene->file.empty() ? tr("the set-up now") : QString::fromStdString(scene->file.string()))
            .arg(scene->tracks.size())
            .arg(scene->obstacles.size()));
  }
  overlay_->show({}, markers);
}

BackgroundTask* SkillApplyPanel::apply() {
  if (job_) return nullptr;
  if (!scene_) {
    say(tr("no scene: load a SCENE.json or take the scene from the set-up"));
    return nullptr;
  }
  // The store and the task's apply settings are read here, on the GUI thread; the worker only computes.
  nlohmann::json knowledge;
  skill::InstantiationSettings settings;
  try {
    knowledge = skill::KnowledgeBase(context_.store).knowledge(task_);
    settings = skill::loadInstantiationSettings(task_);
  } catch (const std::exception& e) {  // ConfigError names file and key
    say(QString::fromStdString(e.what()), true);
    return nullptr;
  }
  demonstrations_ = knowledge.value("demonstrations", 0);
  refresh();
  if (demonstrations_ == 0) {
    say(tr("the knowledge base holds no demonstrations of task '%1'").arg(QString::fromStdString(task_.name)), true);
    return nullptr;
  }
  stopPlay();
  result_.reset();
  primitives_->setRowCount(0);
  say(tr("applying %1 ...").arg(QString::fromStdString(task_.name)));
  auto out = std::make_shared<skill::SkillResult>();
  applied_ = appliedScene();
  const int maps = count2d(task_);
  job_ = new BackgroundTask(this, tr("Applying the skill"),
                            [task = task_, settings, knowledge, scene = *applied_, maps, out](TaskProgress& progress) {
                              const skill::Instantiator inst(task, settings,
                                                             progressBackend(progress, maps, settings.threads));
                              *out = inst.apply(knowledge, scene);
                              progress.setFraction(1.0);
                            });
  job_->setDialogShown(false);  // the panel has its own bar and Cancel button
  connect(job_, &BackgroundTask::progressed, this,
          [this](double f) { progress_->setValue(static_cast<int>(f * TaskProgress::kSteps)); });
  connect(job_, &BackgroundTask::finished, this, [this, out](BackgroundTask::Outcome outcome) {
    const QString error = job_->error();
    job_->deleteLater();
    job_ = nullptr;
    applied(outcome, error, out);
  });
  apply_button_->setEnabled(false);
  cancel_button_->setEnabled(true);
  progress_->setValue(0);
  job_->start();
  return job_;
}

void SkillApplyPanel::cancel() {
  if (job_) job_->cancel();
}

void SkillApplyPanel::applied(BackgroundTask::Outcome outcome, const QString& error,
                              const std::shared_ptr<skill::SkillResult>& out) {
  apply_button_->setEnabled(true);
  cancel_button_->setEnabled(false);
  switch (outcome) {
    case BackgroundTask::Outcome::Cancelled:
      progress_->setValue(0);
      say(tr("cancelled"));
      return;
    case BackgroundTask::Outcome::Failed: say(tr("failed: %1").arg(error), true); return;
    case BackgroundTask::Outcome::Finished: break;
  }
  result_ = std::move(*out);
  showResult();
}

void SkillApplyPanel::showResult() {
  if (!result_->ok) {
    skill::SkillResult refused = std::move(*result_);
    showScene();  // the scene's markers only; clears the result
    say(tr("refused: %1").arg(QString::fromStdString(refused.reason)), true);
    context_.say("skill refused: " + refused.reason);
    result_ = std::move(refused);  // the refusal stays readable
    return;
  }
  const skill::SkillResult& r = *result_;
  for (const skill::InstantiatedPrimitive& p : r.primitives) {
    const int row = primitives_->rowCount();
    primitives_->insertRow(row);
    primitives_->setItem(row, 0, readOnlyCell(QString::number(p.id.track)));
    primitives_->setItem(row, 1, readOnlyCell(QString::fromStdString(p.id.str())));
    primitives_->setItem(row, 2, readOnlyCell(QString::fromLatin1(skill::toString(p.type))));
    primitives_->setItem(row, 3, readOnlyCell(QString::number(p.t0, 'f', 3)));
    primitives_->setItem(row, 4, readOnlyCell(QString::number(p.t1, 'f', 3)));
  }
  std::vector<OverlayLine> lines;
  for (const auto& [track, samples] : r.recording.tracks) {
    OverlayLine line{{}, toSbColor(track)};
    double next = -1e300;
    for (const io::TrajectorySample& s : samples)
      if (s.t >= next || &s == &samples.back()) {
        line.points.push_back(s.position);
        next = s.t + kPathStepS;
      }
    lines.push_back(std::move(line));
  }
  for (const skill::FluidInstance& f : r.fluids)
    if (f.traced.size() > 1) lines.push_back({f.traced, SbColor(1.0f, 1.0f, 1.0f)});
  std::vector<OverlayMarker> markers;
  for (const model::SceneObstacle& o : applied_->obstacles)
    markers.push_back(
        {o.center_mm, SbColor(0.9f, 0.2f, 0.1f),
         static_cast<float>(o.type == model::SceneObstacle::Type::Sphere ? o.radius_mm : o.boundingHalf().maxCoeff())});
  overlay_->show(lines, markers);
  QStringList timing;
  for (const auto& [key, ms] : r.timing_ms)
    timing << QString("%1 %2 ms").arg(QString::fromStdString(key)).arg(ms, 0, 'f', 0);
  say(tr("ok: %1 s, %2 primitives on %3 tracks; %4")
          .arg(r.duration, 0, 'f', 2)
          .arg(r.primitives.size())
          .arg(r.recording.tracks.size())
          .arg(timing.join(", ")));
  context_.say(QString("skill %1 applied: %2 s")
                   .arg(QString::fromStdString(task_.name))
                   .arg(r.duration, 0, 'f', 2)
                   .toStdString());
}

QString SkillApplyPanel::message() const { return summary_->text(); }

void SkillApplyPanel::say(const QString& text, bool refusal) {
  summary_->setStyleSheet(refusal ? "color: #b00000;" : "");
  summary_->setText(text);
}

void SkillApplyPanel::play() {
  if (!result_ || !result_->ok || result_->recording.empty()) return;
  play_t_ = 0.0;
  play_joints_.clear();
  for (const model::Track& t : scene_->setup.tracks) play_joints_[t.id] = kinematics::ArmJoints{t.home, {}};
  playStep();
  play_timer_->start();
}

void SkillApplyPanel::stopPlay() {
  if (play_timer_) play_timer_->stop();
}

bool SkillApplyPanel::playing() const { return play_timer_->isActive(); }

void SkillApplyPanel::playStep() {
  const model::SetUp& setup = scene_->setup;
  for (const auto& [track, samples] : result_->recording.tracks) {
    if (!play_joints_.count(track) || samples.empty()) continue;
    const io::TrajectorySample& s = sampleAtOrBefore(samples, play_t_);
    const kinematics::ArmSolution sol = setup.track(track).kinematics().solve(
        kinematics::Pose{s.position, s.orientation}.toTransform(), play_joints_[track]);
    if (sol.ok) play_joints_[track] = sol.joints;
    context_.showJoints(track, play_joints_[track]);
  }
  if (play_t_ >= result_->duration) {
    stopPlay();
    return;
  }
  play_t_ = std::min(result_->duration, play_t_ + kPlayPeriodMs / 1000.0);
}

std::optional<trajectory::PlanCheck> SkillApplyPanel::executionPlan(std::string& why) const {
  if (!result_ || !result_->ok || !applied_) {
    why = "apply the skill first";
    return std::nullopt;
  }
  try {
    collision::CollisionRules rules;
    rules.instrument_wrist_contacts = skill::loadInstantiationSettings(task_).instrument_contacts;
    robots_->setRules(rules);
    trajectory::PlanCheck check = trajectory::checkRecording(applied_->setup, result_->recording, rules);
    if (check.ok()) return check;
    why = check.problems().front();
  } catch (const std::exception& e) {
    why = e.what();
  }
  return std::nullopt;
}

bool SkillApplyPanel::saveSkill(const std::filesystem::path& file) {
  if (!result_ || !result_->ok) {
    say(tr("no skill to save: apply one first"), true);
    return false;
  }
  try {
    io::writeTrajectoryCsv(file, result_->recording);  // io::AtomicFile inside: all or nothing
  } catch (const std::exception& e) {
    say(tr("not saved: %1").arg(QString::fromStdString(e.what())), true);
    return false;
  }
  context_.say("skill saved to " + file.string());
  return true;
}

}  // namespace aramis::gui
