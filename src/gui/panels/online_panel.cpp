#include "panels/online_panel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QShortcut>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>
#include <map>
#include <utility>

#include "aramis/control/launcher.hpp"
#include "aramis/control/live_console.hpp"
#include "aramis/control/teleop_link.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/skill/knowledge_base.hpp"
#include "aramis/teleop/script_player.hpp"
#include "console_overlay.hpp"
#include "master_pad.hpp"
#include "panels/overlay.hpp"
#include "panels/plot_widget.hpp"
#include "setup_model.hpp"

namespace aramis::gui {

namespace {
constexpr double kTick_s = 0.02;         // one timer tick of simulated time
constexpr double kSampleEvery_s = 0.01;  // rows of the run and points of the force plot
}  // namespace

OnlinePanel::OnlinePanel(const PanelContext& context, QWidget* parent) : QWidget(parent), context_(context) {
  buildUi();
  const std::filesystem::path dir = model::resolveModel("programs", "two-arms-manual").parent_path();
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  for (const std::string& n : names) program_box_->addItem(QString::fromStdString(n));
  setProgram("two-arms-manual");
}

OnlinePanel::~OnlinePanel() { live_.reset(); }

void OnlinePanel::buildUi() {
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(sourceForm());
  layout->addWidget(optionsBox());
  layout->addLayout(buttonRow());
  pad_holder_ = new QWidget;
  pad_holder_->setLayout(new QVBoxLayout);
  pad_holder_->layout()->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(pad_holder_);
  rebuildPad();
  skill_label_ = new QLabel;
  skill_label_->setObjectName("skill_status");
  skill_label_->setWordWrap(true);
  layout->addWidget(skill_label_);
  skill_overlay_ = std::make_unique<OverlayLayer>(context_.overlay, "online.skill");
  force_plot_ = new PlotWidget(tr("t [s]"), tr("force N"));
  layout->addWidget(force_plot_, 1);

  timer_ = new QTimer(this);
  timer_->setInterval(static_cast<int>(kTick_s * 1000.0));
  connect(timer_, &QTimer::timeout, this, [this] { advance(kTick_s); });
  addActivityShortcuts();
  showPhase();
}

// The program, the masters (live or a console script) and the force profile of the measured forces.
QFormLayout* OnlinePanel::sourceForm() {
  auto* form = new QFormLayout;
  program_box_ = new QComboBox;
  program_box_->setObjectName("program");
  connect(program_box_, &QComboBox::textActivated, this,
          [this](const QString& name) { guarded(this, tr("Program"), [&] { setProgram(name.toStdString()); }); });
  form->addRow(tr("Program"), program_box_);
  masters_box_ = new QComboBox;
  masters_box_->setObjectName("masters");
  masters_box_->addItem(tr("live: the set-up's PHANToMs and pedals"));
  masters_box_->addItem(tr("console script"));
  connect(masters_box_, qOverload<int>(&QComboBox::activated), this, [this](int i) {
    guarded(this, tr("Masters"), [&] { setMasterSource(i == 0 ? MasterSource::Live : MasterSource::Script); });
  });
  form->addRow(tr("Masters"), masters_box_);
  form->addRow(tr("Console script"), scriptRow());
  force_edit_ = new QLineEdit;
  force_edit_->setPlaceholderText(tr("force profile, e.g. sine:1.5,0.4"));
  connect(force_edit_, &QLineEdit::editingFinished, this, [this] {
    guarded(this, tr("Force profile"), [this] { setForceProfile(force_edit_->text().toStdString()); });
  });
  form->addRow(tr("Measured forces"), force_edit_);
  return form;
}

QHBoxLayout* OnlinePanel::scriptRow() {
  script_edit_ = new QLineEdit;
  script_edit_->setPlaceholderText(tr("console script (docs/formats/console-script.md)"));
  return fileRow(this, script_edit_, tr("Console script"), tr("Scripts (*.csv)"), [this](const QString& f) {
    guarded(this, tr("Console script"), [&] { setScript(f.toStdString()); });
  });
}

QGroupBox* OnlinePanel::optionsBox() {
  auto* options = new QGroupBox(tr("Options"));
  auto* ol = new QFormLayout(options);
  simulation_only_ = new QCheckBox(tr("Simulation only"));
  collision_ = new QCheckBox(tr("Collision detection"));
  measure_ = new QCheckBox(tr("Measure forces"));
  feedback_ = new QCheckBox(tr("Force feedback"));
  feedback_->setObjectName("force_feedback");
  connect(feedback_, &QCheckBox::toggled, this, [this](bool on) { setForceFeedback(on); });
  contacts_ = new QCheckBox(tr("Virtual contacts"));
  contacts_->setObjectName("virtual_contacts");
  connect(contacts_, &QCheckBox::toggled, this, [this](bool on) {
    if (live_) live_->loop().setVirtualContacts(on);
  });
  write_ = new QCheckBox(tr("Write data"));
  data_set_ = new QLineEdit;
  data_set_->setObjectName("data_set");
  data_set_->setPlaceholderText(tr("data-set name"));
  buildActivityAndAmplification();
  for (QCheckBox* b : {simulation_only_, collision_, measure_, contacts_}) ol->addRow(b);
  ol->addRow(feedback_, amplification_);
  ol->addRow(write_, data_set_);
  ol->addRow(tr("Current activity"), activity_box_);
  return options;
}

void OnlinePanel::buildActivityAndAmplification() {
  activity_box_ = new QComboBox;
  activity_box_->setObjectName("activity");
  connect(activity_box_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int i) {
    activity_ = i < 0 ? 0 : activity_box_->itemData(i).toInt();
    if (live_) live_->loop().setActivity(activity_);
  });
  amplification_ = new QDoubleSpinBox;
  amplification_->setObjectName("feedback_amplification");
  amplification_->setRange(0.0, 10.0);
  amplification_->setSingleStep(0.5);
  amplification_->setDecimals(2);
  amplification_->setPrefix(QStringLiteral("x "));
}

// Start, Stop, Emergency stop and the session's phase.
QHBoxLayout* OnlinePanel::buttonRow() {
  auto* buttons = new QHBoxLayout;
  start_ = new QPushButton(tr("Start"));
  start_->setObjectName("start");
  stop_ = new QPushButton(tr("Stop (start/stop pedal)"));
  stop_->setObjectName("stop");
  estop_ = new QPushButton(tr("Emergency stop"));
  estop_->setObjectName("estop");
  estop_->setStyleSheet("QPushButton { color: white; background: #b00000; font-weight: bold; }");
  connect(estop_, &QPushButton::clicked, this, [this] { emergencyStop(); });
  connect(start_, &QPushButton::clicked, this, [this] { guarded(this, tr("Start"), [this] { start(); }); });
  connect(stop_, &QPushButton::clicked, this, [this] { stop(); });
  phase_ = new QLabel;
  phase_->setObjectName("phase");
  buttons->addWidget(start_);
  buttons->addWidget(stop_);
  buttons->addWidget(estop_);
  buttons->addWidget(phase_, 1);
  return buttons;
}

// Digit d chooses activity code d while the focus is in the panel; a text field keeps its digits (it takes
// them before any shortcut), a digit the program has no activity for is ignored with a status line.
void OnlinePanel::addActivityShortcuts() {
  activity_box_->setToolTip(tr("keys 0-9 choose the activity of that code"));
  for (int d = 0; d <= 9; ++d) {
    auto* key = new QShortcut(QKeySequence(Qt::Key_0 + d), this);
    key->setContext(Qt::WidgetWithChildrenShortcut);
    connect(key, &QShortcut::activated, this, [this, d] {
      if (activity_box_->findData(d) >= 0) {
        setActivity(d);
        context_.say("activity " + activity_box_->currentText().toStdString());
      } else {
        context_.say("program '" + program_.name + "' has no activity " + std::to_string(d));
      }
    });
  }
}

void OnlinePanel::setProgram(const std::string& name_or_path) {
  if (running()) throw model::ConfigError("the program cannot change while a session runs");
  program_ = teleop::Program::loadNamed(name_or_path);
  program_box_->setCurrentText(QString::fromStdString(std::filesystem::path(name_or_path).stem().string()));
  setOptions(program_.options);
  amplification_->setValue(program_.force_feedback.amplification);
  activity_box_->clear();
  for (const auto& [code, label] : program_.activities) activity_box_->addItem(QString::fromStdString(label), code);
  on_stored_ = nullptr;
}

void OnlinePanel::setFeedbackAmplification(double gain) {
  if (running()) throw model::ConfigError("the amplification cannot change while a session runs");
  if (!(gain >= 0.0 && gain <= 10.0)) throw model::ConfigError("force-feedback amplification must be within 0..10");
  amplification_->setValue(gain);
}

double OnlinePanel::feedbackAmplification() const { return amplification_->value(); }

void OnlinePanel::prepareRun(const teleop::Program& program, const std::string& data_set, RunStored on_stored) {
  if (running()) throw model::ConfigError("a study run cannot be prepared while a session runs");
  program_ = program;
  teleop::ProgramOptions o = program.options;
  o.write_data = true;
  o.data_set = data_set;
  setOptions(o);
  amplification_->setValue(program.force_feedback.amplification);
  activity_box_->clear();
  for (const auto& [code, label] : program_.activities) activity_box_->addItem(QString::fromStdString(label), code);
  on_stored_ = std::move(on_stored);
}

void OnlinePanel::setScript(const std::filesystem::path& file) {
  script_ = teleop::ConsoleScript::read(file);
  script_edit_->setText(QString::fromStdString(file.string()));
  setMasterSource(MasterSource::Script);
}

void OnlinePanel::setMasterSource(MasterSource source) {
  if (running()) throw model::ConfigError("the masters cannot change while a session runs");
  source_ = source;
  masters_box_->setCurrentIndex(source == MasterSource::Live ? 0 : 1);
}

// The pad: pedal buttons always; a pad area for every master the set-up's launcher drives by hand.
void OnlinePanel::rebuildPad() {
  std::vector<PadMaster> masters;
  const control::Launcher* launcher = context_.robots ? context_.robots->launcher() : nullptr;
  if (launcher) {
    std::size_t index = 0;
    for (const control::DeviceStatus& d : launcher->devices()) {
      if (d.kind != control::DeviceKind::Master) continue;
      if (auto stylus = launcher->handStylus(index)) masters.push_back({d.name, stylus});
      ++index;
    }
  }
  if (pad_) {
    pad_->hide();
    pad_->deleteLater();  // it may be in one of its own slots
  }
  pad_ = new MasterPad(
      std::move(masters), pedals_, [this] { emergencyStop(); }, launcher ? launcher->pedals() : nullptr);
  pad_->setObjectName("master_pad");
  pad_holder_->layout()->addWidget(pad_);
}

std::optional<teleop::TeleopOutput> OnlinePanel::liveOutput() const {
  if (!live_) return std::nullopt;
  return live_->loop().snapshot().out;
}

void OnlinePanel::setForceProfile(const std::string& spec) {
  forces_.reset();
  if (!spec.empty()) forces_ = sim::ForceProfile::parse(spec);
  force_edit_->setText(QString::fromStdString(spec));
}

teleop::ProgramOptions OnlinePanel::options() const {
  teleop::ProgramOptions o;
  o.simulation_only = simulation_only_->isChecked();
  o.collision_detection = collision_->isChecked();
  o.measure_forces = measure_->isChecked();
  o.force_feedback = feedback_->isChecked();
  o.write_data = write_->isChecked();
  o.virtual_contacts = contacts_->isChecked();
  o.data_set = data_set_->text().toStdString();
  return o;
}

void OnlinePanel::setOptions(const teleop::ProgramOptions& o) {
  simulation_only_->setChecked(o.simulation_only);
  collision_->setChecked(o.collision_detection);
  measure_->setChecked(o.measure_forces);
  feedback_->setChecked(o.force_feedback);
  write_->setChecked(o.write_data);
  contacts_->setChecked(o.virtual_contacts);
  data_set_->setText(QString::fromStdString(o.data_set));
}

void OnlinePanel::setForceFeedback(bool on) {
  if (feedback_->isChecked() != on) feedback_->setChecked(on);
  if (session_) session_->setForceFeedback(on);
  if (live_) live_->loop().setForceFeedback(on);
}

void OnlinePanel::setActivity(int code) {
  const int i = activity_box_->findData(code);
  if (i < 0) throw model::ConfigError("program '" + program_.name + "' has no activity " + std::to_string(code));
  activity_box_->setCurrentIndex(i);
  if (live_) live_->loop().setActivity(code);
}

teleop::SessionPhase OnlinePanel::phase() const {
  if (live_) return live_->loop().snapshot().out.phase;
  return session_ ? session_->phase() : teleop::SessionPhase::Idle;
}

void OnlinePanel::start() {
  if (running()) return;
  if (source_ == MasterSource::Script && !script_)
    throw model::ConfigError("no master console: choose a console script first, or the live masters");
  const teleop::ProgramOptions o = options();
  if (o.write_data && o.data_set.empty()) throw model::ConfigError("write data needs a data-set name");
  teleop::Program program = program_;
  program.options = o;
  program.force_feedback.amplification = amplification_->value();
  session_setup_ = context_.setupWithSceneObjects();  // the session's collision blocking sees the scene objects
  link_.reset();
  recorded_.reset();
  if (source_ == MasterSource::Live) {
    startLive(program);
    return;
  }
  console_ = std::make_unique<teleop::ScriptConsole>(program, *script_);
  session_ = std::make_unique<teleop::TeleopSession>(session_setup_, program, 1000.0);
  if (o.write_data && !o.simulation_only) startUnitRecording(program);
  control::ControlUnit* unit = o.simulation_only || !context_.robots ? nullptr : context_.robots->controlUnit();
  if (unit && !unit->emergencyStopped()) {
    link_ = std::make_unique<control::TeleopLink>(*unit, true);
  } else if (!o.simulation_only) {
    context_.say("no running robots: the session runs as simulation only");
  }
  resetRun(program, o.measure_forces && (forces_ || (link_ && link_->forces())));
  session_->start(t_s_);
  timer_->start();
  showPhase();
}

// The force progression: the instruments' measured forces (when measured), then the masters' fed-back ones.
void OnlinePanel::resetRun(const teleop::Program& program, bool plot_forces) {
  done_ = nullptr;
  estop_pending_ = false;
  t_s_ = 0.0;
  next_sample_s_ = 0.0;
  connected_ = stopping_ = last_startstop_ = false;
  cycles_ = blocked_ = 0;
  run_ = {};
  run_activity_.clear();
  stored_.reset();
  std::vector<PlotSeries> series;
  plot_forces_ = plot_forces;
  if (plot_forces_)
    for (const model::Track& t : context_.setup.tracks)
      series.push_back({tr("instrument %1").arg(t.id), trackColor(t.id), {}, {}});
  for (const teleop::MasterConnection& c : program.connections)
    series.push_back({tr("fed back to %1").arg(QString::fromStdString(c.master)), Qt::darkGray, {}, {}});
  force_plot_->clear();
  force_plot_->setSeries(std::move(series));
}

// Live: the session runs in the console loop's real-time thread on the running unit; the panel polls it.
void OnlinePanel::startLive(const teleop::Program& program) {
  control::ControlUnit* unit = context_.robots ? context_.robots->controlUnit() : nullptr;
  if (!unit || unit->phantomCount() == 0 || unit->emergencyStopped())
    throw model::ConfigError(
        "the live masters need the set-up's devices running: connect them and switch the servos on "
        "(Devices panel), or choose a console script");
  control::LiveConsoleOptions lo;
  lo.robots = !program.options.simulation_only;
  lo.pedals.push_back(&pedals_);
  if (const control::Launcher* launcher = context_.robots->launcher())
    if (launcher->pedals()) lo.pedals.push_back(launcher->pedals());
  if (const collision::SceneObjects* objects = context_.sceneObjects())
    for (const collision::SceneObject& o : objects->objects()) lo.contact_boxes.push_back(o.box);
  lo.loop.record_every_s = kSampleEvery_s;
  lo.skill = skillBinding(program);
  if (program.options.write_data && lo.robots) startUnitRecording(program);
  try {
    live_ = std::make_unique<control::LiveConsole>(session_setup_, program, *unit, std::move(lo));
  } catch (const std::invalid_argument& e) {
    stopUnitRecording();
    throw model::ConfigError(e.what());
  }
  resetRun(program, program.options.measure_forces && unit->forceSensor() != nullptr);
  rebuildPad();
  live_->loop().setActivity(activity_);
  live_->start();
  pad_->setFocus();
  timer_->start();
  context_.say("live console: press the start/stop pedal (Return on the master pad) once the instruments are in");
  showPhase();
}

void OnlinePanel::pollLive() {
  const control::ConsoleSnapshot snap = live_->loop().snapshot();
  const teleop::TeleopOutput& out = snap.out;
  t_s_ = out.t_s;
  cycles_ = snap.cycles;
  if (!live_->robots())
    for (std::size_t i = 0; i < out.tracks.size(); ++i)
      if (out.tracks[i].present) context_.showJoints(static_cast<int>(i) + 1, out.tracks[i].joints);
  plot(out.t_s, out, snap.gauge_force_n);
  showOverlay(out, snap.gauge_force_n);
  pollSkill(out);
  if (live_->loop().ended()) finish();
}

// The program's skill with the store's knowledge of it, the session's set-up and the scene objects as obstacles;
// none (said) where the program names none or nothing is learned.
std::optional<control::SkillBinding> OnlinePanel::skillBinding(const teleop::Program& program) {
  skill_status_.clear();
  skill_generation_ = 0;
  skill_state_ = teleop::SkillState::None;
  skill_label_->clear();
  skill_overlay_->clear();
  if (program.skill.task.empty() || program.pedal("skill").empty()) return std::nullopt;
  control::SkillBinding b;
  try {
    b.task = skill::loadTaskNamed(program.skill.task);
    b.knowledge = skill::KnowledgeBase(context_.store).knowledge(b.task);
    b.settings = skill::loadInstantiationSettings(b.task);
  } catch (const std::exception& e) {  // ConfigError names the file and key
    skill_label_->setText(tr("skill pedal off: %1").arg(QString::fromStdString(e.what())));
    return std::nullopt;
  }
  if (b.knowledge.value("demonstrations", 0) == 0) {
    skill_label_->setText(
        tr("skill pedal off: the store holds no demonstrations of task '%1'").arg(QString::fromStdString(b.task.name)));
    return std::nullopt;
  }
  b.setup = session_setup_;
  if (const collision::SceneObjects* objects = context_.sceneObjects())
    b.obstacles = collision::sceneObstacles(objects->objects());
  return b;
}

const control::SkillTrigger* OnlinePanel::skillTrigger() const { return live_ ? live_->skill() : nullptr; }

QString OnlinePanel::skillStatus() const { return QString::fromStdString(skill_status_); }

// What the skill does: its line (panel, status bar, the endoscope's run state) and, from the preview to the end of
// the run, the instantiated paths in the 3D view.
void OnlinePanel::pollSkill(const teleop::TeleopOutput& out) {
  const control::SkillTrigger* trigger = skillTrigger();
  if (!trigger) return;
  const std::string status = trigger->status();
  if (status != skill_status_) {
    skill_status_ = status;
    skill_label_->setText(QString::fromStdString(status));
    context_.say(status);
    if (context_.show_run_state) context_.show_run_state(out.skill.state == teleop::SkillState::None ? "" : status);
  }
  const bool shown = out.skill.state == teleop::SkillState::Preview || out.skill.state == teleop::SkillState::Running;
  if (shown && trigger->generation() != skill_generation_) {
    skill_generation_ = trigger->generation();
    std::vector<OverlayLine> lines;
    if (const auto result = trigger->result(); result && result->ok)
      for (const auto& [track, samples] : result->recording.tracks) {
        OverlayLine line{{}, toSbColor(track)};
        for (std::size_t i = 0; i < samples.size(); i += 10) line.points.push_back(samples[i].position);
        if (!samples.empty()) line.points.push_back(samples.back().position);
        lines.push_back(std::move(line));
      }
    skill_overlay_->show(lines);
  }
  if (!shown && skill_state_ != out.skill.state) {
    skill_overlay_->clear();
    skill_generation_ = 0;
    if (context_.show_run_state) context_.show_run_state("");
  }
  skill_state_ = out.skill.state;
}

void OnlinePanel::plot(double t, const teleop::TeleopOutput& out,
                       const std::array<std::optional<kinematics::Vector3>, teleop::kMaxTracks>& gauge) {
  // One series per track of the set-up when forces are plotted (a track without a force this cycle: no point).
  std::size_t series = 0;
  if (plot_forces_)
    for (const model::Track& tr : context_.setup.tracks) {
      const auto& f = gauge[static_cast<std::size_t>(tr.id - 1)];
      if (f) force_plot_->appendPoint(series, t, f->norm());
      ++series;
    }
  const std::size_t masters = std::min<std::size_t>(program_.connections.size(), teleop::kMaxMasters);
  for (std::size_t m = 0; m < masters; ++m) force_plot_->appendPoint(series++, t, out.master_force_n[m].norm());
}

// What the endoscope view draws over the image: each master's arm, snap state and alignment, the forces, the stop.
void OnlinePanel::showOverlay(const teleop::TeleopOutput& out,
                              const std::array<std::optional<kinematics::Vector3>, teleop::kMaxTracks>& gauge) {
  if (!context_.show_overlay) return;
  ConsoleOverlay o;
  const teleop::Program& program = live_ ? live_->program() : session_->program();
  for (std::size_t m = 0; m < program.connections.size() && m < teleop::kMaxMasters; ++m)
    o.masters.push_back({program.connections[m].master, out.master_track[m], teleop::toString(out.snap[m]),
                         out.alignment_error_rad[m], program.snap.align_threshold_rad, out.master_force_n[m].norm()});
  for (std::size_t i = 0; i < gauge.size(); ++i)
    if (gauge[i]) o.instrument_force_n[static_cast<int>(i) + 1] = gauge[i]->norm();
  o.estop = out.phase == teleop::SessionPhase::Stopped;
  context_.show_overlay(o);
}

void OnlinePanel::stop() {
  if (live_) live_->loop().requestRetract();
  if (running()) stopping_ = true;
}

void OnlinePanel::emergencyStop() {
  if (!running()) return;
  if (live_) {
    live_->loop().requestEmergencyStop();  // the loop's next cycle (1 ms); the unit stops the robots with it
    if (control::ControlUnit* unit = context_.robots ? context_.robots->controlUnit() : nullptr)
      if (live_->robots()) unit->emergencyStop(control::TeleopLink::kPedalReason);
    return;
  }
  estop_pending_ = true;
  advance(0.001);  // at once, not at the next timer tick
}

void OnlinePanel::advance(double seconds) {
  if (live_) {
    pollLive();
    return;
  }
  const auto n = static_cast<long>(std::lround(seconds * 1000.0));
  for (long k = 0; k < n && session_; ++k) step(t_s_ + 0.001);
  if (!session_ || !done_) return;
  const teleop::TeleopOutput& out = *done_;
  for (std::size_t i = 0; i < out.tracks.size(); ++i)
    if (out.tracks[i].present) context_.showJoints(static_cast<int>(i) + 1, out.tracks[i].joints);
  showOverlay(out, last_gauge_);
  showPhase();
}

void OnlinePanel::step(double t) {
  t_s_ = t;
  // The servos switched off under the session (the model ends its unit): the session goes on as simulation only.
  if (link_ && (!context_.robots || context_.robots->controlUnit() != &link_->unit())) {
    link_.reset();
    context_.say("the robots went away: the session goes on as simulation only");
  }
  const teleop::SessionPhase before = session_->phase();
  // The operator's pedal: connect once moved in (unless the script has its own), retract on Stop.
  const bool connect_now = before == teleop::SessionPhase::Ready && !connected_;
  if (connect_now) {
    connected_ = true;
    script_offset_s_ = t - console_->script().start_s();
  }
  teleop::ConsoleInput in;
  // The panel's clock sums ticks: a row is due within 1e-9 s.
  if (connected_) in = console_->advanceTo(t - script_offset_s_, 1e-9);
  in.t_s = t;
  in.activity = activity_;
  if (connect_now && !console_->script().hasPedal(session_->program().pedal("startstop")))
    in.pedals[teleop::kStartStop] = true;
  if (session_->program().options.measure_forces && link_ && link_->forces()) {
    link_->takeForces(in);
  } else if (session_->program().options.measure_forces && forces_) {
    for (const model::Track& tr : context_.setup.tracks) {
      const std::array<double, 3> f = forces_->at(t, tr.id);
      in.gauge_force_n[static_cast<std::size_t>(tr.id - 1)] = kinematics::Vector3(f[0], f[1], f[2]);
    }
  }
  if (estop_pending_) in.pedals[teleop::kEstop] = true;
  // Stop: a press of the startstop pedal (a release first when it is held).
  if (stopping_ && before == teleop::SessionPhase::Operating) in.pedals[teleop::kStartStop] = !last_startstop_;
  last_startstop_ = in.pedals[teleop::kStartStop];
  const teleop::TeleopOutput& out = link_ ? link_->command(session_->step(in)) : session_->step(in);
  done_ = &out;
  ++cycles_;
  if (out.flags.collision_blocked) ++blocked_;
  if (t + 1e-9 >= next_sample_s_) {
    next_sample_s_ = t + kSampleEvery_s;
    if (out.phase == teleop::SessionPhase::Operating) record(out, in);
    plot(t, out, in.gauge_force_n);
    last_gauge_ = in.gauge_force_n;
  }
  const bool ended = before != teleop::SessionPhase::Idle && out.phase == teleop::SessionPhase::Idle;
  if (ended || out.phase == teleop::SessionPhase::Stopped) finish();
}

// One row of the run per track (the measured forces included) and the activity when it changed.
void OnlinePanel::record(const teleop::TeleopOutput& out, const teleop::ConsoleInput& in) {
  teleop::appendCycle(out, in, run_, run_activity_);
}

// The unit is restarted with a recorder of its own connection to the store (the arms hold meanwhile), so that
// every robot tick of every track is stored while the session runs, as aramis-cli teleop --db does.
void OnlinePanel::startUnitRecording(const teleop::Program& program) {
  if (!context_.robots || context_.store_url.empty() || !context_.robots->servosOn()) return;
  storage::RecorderConfig config;
  config.url = context_.store_url;
  config.session.name = program.options.data_set;
  config.session.setup = context_.setup.name;
  config.session.program = program.name;
  config.session.operator_name = "aramis GUI";
  config.tracks.clear();
  for (const model::Track& t : context_.setup.tracks) config.tracks.push_back(t.id);
  try {
    recording_ = context_.robots->startRecording(std::make_unique<storage::Recorder>(
        config, storage::Recorder::Connector{}, [this](const std::string& line) { context_.say(line); }));
  } catch (const std::exception& e) {
    context_.say(std::string("the session is not recorded per robot tick: ") + e.what());
  }
}

void OnlinePanel::stopUnitRecording() {
  if (!recording_ || !context_.robots) return;
  recording_ = false;
  recorded_ = context_.robots->stopRecording();
  if (recorded_)
    context_.say("recorded " + std::to_string(recorded_->counters.stored) + " robot samples (" +
                 std::to_string(recorded_->counters.lost) + " lost) as session " + std::to_string(recorded_->session));
}

void OnlinePanel::finish() {
  timer_->stop();
  teleop::ProgramOptions o;
  teleop::SessionPhase last = teleop::SessionPhase::Idle;
  if (live_) {
    live_->finish();  // the loop thread ends: what it recorded is the panel's now
    o = live_->program().options;
    last = live_->loop().snapshot().out.phase;
    run_ = live_->loop().run();
    run_activity_ = live_->loop().runActivity();
    cycles_ = live_->loop().cycles();
    blocked_ = live_->loop().collisionBlockedCycles();
    latency_ = live_->loop().latency();
    live_.reset();
    skill_overlay_->clear();
  } else {
    o = session_->program().options;
    last = session_->phase();
    session_.reset();
    console_.reset();
  }
  link_.reset();  // the unit and its robots stay with the main window's model
  stopUnitRecording();
  done_ = nullptr;
  if (o.write_data && !run_.empty()) {
    try {
      stored_ = context_.store.importTrajectory(o.data_set, run_);
      context_.say("stored the session as '" + o.data_set + "'");
      if (on_stored_) std::exchange(on_stored_, nullptr)(*stored_, run_activity_);
    } catch (const std::exception& e) {
      context_.say(std::string("the session could not be stored: ") + e.what());
    }
  }
  phase_->setText(tr("ended (%1), %2 cycles, %3 blocked by collisions")
                      .arg(QString::fromLatin1(teleop::toString(last)))
                      .arg(cycles_)
                      .arg(blocked_));
  showPhase();
}

void OnlinePanel::showPhase() {
  if (!running()) {
    if (phase_->text().isEmpty()) phase_->setText(tr("idle"));
    start_->setEnabled(true);
    program_box_->setEnabled(true);
    amplification_->setEnabled(true);
    return;
  }
  start_->setEnabled(false);
  program_box_->setEnabled(false);
  amplification_->setEnabled(false);
  phase_->setText(tr("%1 at %2 s").arg(QString::fromLatin1(teleop::toString(phase()))).arg(t_s_, 0, 'f', 2));
}

}  // namespace aramis::gui
