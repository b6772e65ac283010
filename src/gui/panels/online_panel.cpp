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
#include <QMessageBox>
#include <QPushButton>
#include <QShortcut>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>
#include <map>
#include <utility>

#include "aramis/control/teleop_link.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/teleop/script_player.hpp"
#include "panels/plot_widget.hpp"
#include "setup_model.hpp"

namespace aramis::gui {

namespace {
constexpr double kTick_s = 0.02;         // one timer tick of simulated time
constexpr double kSampleEvery_s = 0.01;  // rows of the run and points of the force plot
}  // namespace

// The script's devices on the session's console input (as teleop::playScript maps them): each device's pose
// and each pedal's state hold until its next row.
struct OnlinePanel::Console {
  Console(const teleop::Program& program, const teleop::ConsoleScript& s) : script(s) {
    for (const auto& [role, pedal] : program.pedals)
      if (const auto r = teleop::pedalRole(role)) pedal_role["pedal-" + pedal] = *r;
    for (std::size_t i = 0; i < program.connections.size() && i < teleop::kMaxMasters; ++i)
      master[program.connections[i].master] = i;
    for (const io::MasterScriptRow& e : script.rows) {
      const bool known = e.is_activity || (e.is_pedal ? pedal_role.count(e.device) > 0 : master.count(e.device) > 0);
      if (!known)
        throw ConfigError("console script line " + std::to_string(e.line) + ": program '" + program.name + "' has no " +
                          e.device);
    }
  }
  // The console at script time t.
  teleop::ConsoleInput at(double t) {
    for (; next < script.rows.size() && script.rows[next].t_s <= t + 1e-9; ++next) {
      const io::MasterScriptRow& e = script.rows[next];
      if (e.is_activity) continue;
      if (e.is_pedal) {
        input.pedals[static_cast<std::size_t>(pedal_role.at(e.device))] = e.button;
      } else {
        teleop::MasterInput& m = input.masters[master.at(e.device)];
        m.present = true;
        m.phantom_T_stylus = e.pose.toTransform();
        m.button = e.button;
      }
    }
    return input;
  }
  bool hasStartStop(const teleop::Program& program) const { return script.hasPedal(program.pedal("startstop")); }

  teleop::ConsoleScript script;
  std::map<std::string, teleop::PedalRole> pedal_role;
  std::map<std::string, std::size_t> master;
  std::size_t next = 0;
  teleop::ConsoleInput input;
};

OnlinePanel::OnlinePanel(const PanelContext& context, QWidget* parent) : QWidget(parent), context_(context) {
  buildUi();
  const std::filesystem::path dir = resolveModel("programs", "two-arms-manual").parent_path();
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  for (const std::string& n : names) program_box_->addItem(QString::fromStdString(n));
  setProgram("two-arms-manual");
}

OnlinePanel::~OnlinePanel() = default;

void OnlinePanel::buildUi() {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  program_box_ = new QComboBox;
  program_box_->setObjectName("program");
  connect(program_box_, &QComboBox::textActivated, this, [this](const QString& name) {
    try {
      setProgram(name.toStdString());
    } catch (const std::exception& e) {
      QMessageBox::warning(this, tr("Program"), QString::fromStdString(e.what()));
    }
  });
  form->addRow(tr("Program"), program_box_);
  auto* script_row = new QHBoxLayout;
  script_edit_ = new QLineEdit;
  script_edit_->setPlaceholderText(tr("console script (formats.md 4)"));
  auto* browse = new QPushButton(tr("..."));
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Console script"), {}, tr("Scripts (*.csv)"));
    if (f.isEmpty()) return;
    try {
      setScript(f.toStdString());
    } catch (const std::exception& e) {
      QMessageBox::warning(this, tr("Console script"), QString::fromStdString(e.what()));
    }
  });
  script_row->addWidget(script_edit_, 1);
  script_row->addWidget(browse);
  form->addRow(tr("Master console"), script_row);
  force_edit_ = new QLineEdit;
  force_edit_->setPlaceholderText(tr("force profile, e.g. sine:1.5,0.4"));
  connect(force_edit_, &QLineEdit::editingFinished, this, [this] {
    try {
      setForceProfile(force_edit_->text().toStdString());
    } catch (const std::exception& e) {
      QMessageBox::warning(this, tr("Force profile"), QString::fromStdString(e.what()));
    }
  });
  form->addRow(tr("Measured forces"), force_edit_);
  layout->addLayout(form);

  auto* options = new QGroupBox(tr("Options"));
  auto* ol = new QFormLayout(options);
  simulation_only_ = new QCheckBox(tr("Simulation only"));
  collision_ = new QCheckBox(tr("Collision detection"));
  measure_ = new QCheckBox(tr("Measure forces"));
  feedback_ = new QCheckBox(tr("Force feedback"));
  feedback_->setObjectName("force_feedback");
  connect(feedback_, &QCheckBox::toggled, this, [this](bool on) { setForceFeedback(on); });
  write_ = new QCheckBox(tr("Write data"));
  data_set_ = new QLineEdit;
  data_set_->setObjectName("data_set");
  data_set_->setPlaceholderText(tr("data-set name"));
  activity_box_ = new QComboBox;
  activity_box_->setObjectName("activity");
  connect(activity_box_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { activity_ = i < 0 ? 0 : activity_box_->itemData(i).toInt(); });
  amplification_ = new QDoubleSpinBox;
  amplification_->setObjectName("feedback_amplification");
  amplification_->setRange(0.0, 10.0);
  amplification_->setSingleStep(0.5);
  amplification_->setDecimals(2);
  amplification_->setPrefix(QStringLiteral("x "));
  for (QCheckBox* b : {simulation_only_, collision_, measure_}) ol->addRow(b);
  ol->addRow(feedback_, amplification_);
  ol->addRow(write_, data_set_);
  ol->addRow(tr("Current activity"), activity_box_);
  layout->addWidget(options);

  auto* buttons = new QHBoxLayout;
  start_ = new QPushButton(tr("Start"));
  start_->setObjectName("start");
  stop_ = new QPushButton(tr("Stop (start/stop pedal)"));
  stop_->setObjectName("stop");
  estop_ = new QPushButton(tr("Emergency stop"));
  estop_->setObjectName("estop");
  estop_->setStyleSheet("QPushButton { color: white; background: #b00000; font-weight: bold; }");
  connect(estop_, &QPushButton::clicked, this, [this] { emergencyStop(); });
  connect(start_, &QPushButton::clicked, this, [this] {
    try {
      start();
    } catch (const std::exception& e) {
      QMessageBox::warning(this, tr("Start"), QString::fromStdString(e.what()));
    }
  });
  connect(stop_, &QPushButton::clicked, this, [this] { stop(); });
  phase_ = new QLabel;
  phase_->setObjectName("phase");
  buttons->addWidget(start_);
  buttons->addWidget(stop_);
  buttons->addWidget(estop_);
  buttons->addWidget(phase_, 1);
  layout->addLayout(buttons);

  force_plot_ = new PlotWidget(tr("t [s]"), tr("force N"));
  layout->addWidget(force_plot_, 1);

  timer_ = new QTimer(this);
  timer_->setInterval(static_cast<int>(kTick_s * 1000.0));
  connect(timer_, &QTimer::timeout, this, [this] { advance(kTick_s); });
  addActivityShortcuts();
  showPhase();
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
  if (running()) throw ConfigError("the program cannot change while a session runs");
  program_ = teleop::Program::loadNamed(name_or_path);
  program_box_->setCurrentText(QString::fromStdString(std::filesystem::path(name_or_path).stem().string()));
  setOptions(program_.options);
  amplification_->setValue(program_.force_feedback.amplification);
  activity_box_->clear();
  for (const auto& [code, label] : program_.activities) activity_box_->addItem(QString::fromStdString(label), code);
  on_stored_ = nullptr;
}

void OnlinePanel::setFeedbackAmplification(double gain) {
  if (running()) throw ConfigError("the amplification cannot change while a session runs");
  if (!(gain >= 0.0 && gain <= 10.0)) throw ConfigError("force-feedback amplification must be within 0..10");
  amplification_->setValue(gain);
}

double OnlinePanel::feedbackAmplification() const { return amplification_->value(); }

void OnlinePanel::prepareRun(const teleop::Program& program, const std::string& data_set, RunStored on_stored) {
  if (running()) throw ConfigError("a study run cannot be prepared while a session runs");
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
  o.data_set = data_set_->text().toStdString();
  return o;
}

void OnlinePanel::setOptions(const teleop::ProgramOptions& o) {
  simulation_only_->setChecked(o.simulation_only);
  collision_->setChecked(o.collision_detection);
  measure_->setChecked(o.measure_forces);
  feedback_->setChecked(o.force_feedback);
  write_->setChecked(o.write_data);
  data_set_->setText(QString::fromStdString(o.data_set));
}

void OnlinePanel::setForceFeedback(bool on) {
  if (feedback_->isChecked() != on) feedback_->setChecked(on);
  if (session_) session_->setForceFeedback(on);
}

void OnlinePanel::setActivity(int code) {
  const int i = activity_box_->findData(code);
  if (i < 0) throw ConfigError("program '" + program_.name + "' has no activity " + std::to_string(code));
  activity_box_->setCurrentIndex(i);
}

teleop::SessionPhase OnlinePanel::phase() const { return session_ ? session_->phase() : teleop::SessionPhase::Idle; }

void OnlinePanel::start() {
  if (running()) return;
  if (!script_) throw ConfigError("no master console: choose a console script first");
  const teleop::ProgramOptions o = options();
  if (o.write_data && o.data_set.empty()) throw ConfigError("write data needs a data-set name");
  teleop::Program program = program_;
  program.options = o;
  program.force_feedback.amplification = amplification_->value();
  console_ = std::make_unique<Console>(program, *script_);
  session_setup_ = context_.setupWithSceneObjects();  // the session's collision blocking sees the scene objects
  session_ = std::make_unique<teleop::TeleopSession>(session_setup_, program, 1000.0);
  link_.reset();
  recorded_.reset();
  if (o.write_data && !o.simulation_only) startUnitRecording(program);
  control::ControlUnit* unit = o.simulation_only || !context_.robots ? nullptr : context_.robots->controlUnit();
  if (unit && !unit->emergencyStopped()) {
    link_ = std::make_unique<control::TeleopLink>(*unit, true);
  } else if (!o.simulation_only) {
    context_.say("no running robots: the session runs as simulation only");
  }
  done_ = nullptr;
  estop_pending_ = false;
  t_s_ = 0.0;
  next_sample_s_ = 0.0;
  connected_ = stopping_ = last_startstop_ = false;
  cycles_ = blocked_ = 0;
  run_ = {};
  run_activity_.clear();
  stored_.reset();
  // The force progression: the instruments' measured forces (when measured), then the masters' fed-back ones.
  std::vector<PlotSeries> series;
  plot_forces_ = o.measure_forces && (forces_ || (link_ && link_->forces()));
  if (plot_forces_)
    for (const Track& t : context_.setup.tracks)
      series.push_back({tr("instrument %1").arg(t.id), trackColor(t.id), {}, {}});
  for (const teleop::MasterConnection& c : program.connections)
    series.push_back({tr("fed back to %1").arg(QString::fromStdString(c.master)), Qt::darkGray, {}, {}});
  force_plot_->clear();
  force_plot_->setSeries(std::move(series));
  session_->start(t_s_);
  timer_->start();
  showPhase();
}

void OnlinePanel::stop() {
  if (running()) stopping_ = true;
}

void OnlinePanel::emergencyStop() {
  if (!running()) return;
  estop_pending_ = true;
  advance(0.001);  // at once, not at the next timer tick
}

void OnlinePanel::advance(double seconds) {
  const auto n = static_cast<long>(std::lround(seconds * 1000.0));
  for (long k = 0; k < n && session_; ++k) step(t_s_ + 0.001);
  if (!session_ || !done_) return;
  const teleop::TeleopOutput& out = *done_;
  for (std::size_t i = 0; i < out.tracks.size(); ++i)
    if (out.tracks[i].present) context_.showJoints(static_cast<int>(i) + 1, out.tracks[i].joints);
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
    script_offset_s_ = t - console_->script.start_s();
  }
  teleop::ConsoleInput in;
  if (connected_) in = console_->at(t - script_offset_s_);
  in.t_s = t;
  in.activity = activity_;
  if (connect_now && !console_->hasStartStop(session_->program())) in.pedals[teleop::kStartStop] = true;
  if (session_->program().options.measure_forces && link_ && link_->forces()) {
    link_->takeForces(in);
  } else if (session_->program().options.measure_forces && forces_) {
    for (const Track& tr : context_.setup.tracks) {
      const std::array<double, 3> f = forces_->at(t, tr.id);
      in.gauge_force_n[static_cast<std::size_t>(tr.id - 1)] = kin::Vector3(f[0], f[1], f[2]);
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
    // One series per track of the set-up when forces are plotted (a track without a force this cycle: no point).
    std::size_t series = 0;
    if (plot_forces_)
      for (const Track& tr : context_.setup.tracks) {
        const auto& f = in.gauge_force_n[static_cast<std::size_t>(tr.id - 1)];
        if (f) force_plot_->appendPoint(series, t, f->norm());
        ++series;
      }
    for (std::size_t m = 0; m < session_->program().connections.size() && m < teleop::kMaxMasters; ++m)
      force_plot_->appendPoint(series++, t, out.master_force_n[m].norm());
  }
  const bool ended = before != teleop::SessionPhase::Idle && out.phase == teleop::SessionPhase::Idle;
  if (ended || out.phase == teleop::SessionPhase::Stopped) finish();
}

// One row of the run per track (the measured forces included) and the activity when it changed.
void OnlinePanel::record(const teleop::TeleopOutput& out, const teleop::ConsoleInput& in) {
  teleop::appendToRecording(out, run_);
  for (std::size_t i = 0; i < out.tracks.size(); ++i)
    if (out.tracks[i].present && in.gauge_force_n[i])
      run_.tracks[static_cast<int>(i) + 1].back().force = *in.gauge_force_n[i];
  if (run_activity_.empty() || run_activity_.back().second != out.activity)
    run_activity_.emplace_back(out.t_s, out.activity);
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
  for (const Track& t : context_.setup.tracks) config.tracks.push_back(t.id);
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
  const teleop::ProgramOptions o = session_->program().options;
  const teleop::SessionPhase last = session_->phase();
  session_.reset();
  console_.reset();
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
  if (!session_) {
    if (phase_->text().isEmpty()) phase_->setText(tr("idle"));
    start_->setEnabled(true);
    program_box_->setEnabled(true);
    amplification_->setEnabled(true);
    return;
  }
  start_->setEnabled(false);
  program_box_->setEnabled(false);
  amplification_->setEnabled(false);
  phase_->setText(tr("%1 at %2 s").arg(QString::fromLatin1(teleop::toString(session_->phase()))).arg(t_s_, 0, 'f', 2));
}

}  // namespace aramis::gui
