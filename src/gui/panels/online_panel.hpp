#pragma once
// The online GUI of thesis 3.4.1 (fig. 3.19) bound to teleop::TeleopSession: program selection, the options of
// the program (simulation only, collision detection, measure forces, force feedback -- switchable while
// running --, write data with the data-set name, the current-activity annotation), Start and Stop, the session
// phase, and the force progression of the session (fig. 2.8): the measured force of every instrument and the
// force fed back to every master, over time.
//
// Masters (MasterSource): live, the default, takes the running set-up's PHANToMs (simulated ones without a script
// driven by hand on the panel's MasterPad) and pedals (the pad's and the set-up's pedal device, OR-ed); the session
// then runs in a control::LiveConsole's real-time loop on the model's running ControlUnit and the panel polls it
// every 20 ms (docs/teleop.md "The live console"). With a console script (docs/formats/console-script.md) the session
// runs on the GUI thread: a timer steps it at the program's servo rate (1 kHz), 20 ms per tick. Unless "simulation
// only" is chosen, the panel drives the main window's robots: a control::TeleopLink bound to the SetUpModel's running
// ControlUnit (PanelContext::robots) streams every cycle's joints to the robot threads, takes the measured forces
// from the unit's force exchange ("measure forces"), passes the activity, the offset pedal and the emergency stop
// on; the run and the 3D view then show what the robots did (their measured joints). A scripted session without
// a unit (OfflineSetUpModel, servos off) runs "simulation only"; the instruments' measured forces come from the
// unit's force chain, or without robots from a force profile (sim::ForceProfile) when "measure forces" is on.
// Every poll also draws the console's state over the endoscope view (PanelContext::show_overlay).
// The learned skill on the skill pedal (K on the pad; docs/teleop.md "The knot on a foot switch"): where the live
// program names a skill task and the store holds demonstrations of it, a control::SkillTrigger instantiates it at
// the held tips when the pedal asks; the panel shows what it does (a line, the endoscope overlay's run state) and
// the instantiated paths in the 3D view while the preview waits for the pedal and while it runs.
// With "write data" the session's tip trajectories (format 1, forces included) are stored under the data-set
// name when the session ends, so that they appear in the trajectory & learning panel.
// The force-feedback amplification is chosen by hand before a session (the program's value by default), or by a
// study's condition (prepareRun: the study panel hands over the condition's program and tags the stored run).
// The current-activity annotation goes with every cycle into the session (and the robots' unit) and is kept over
// the run (runActivity), so that a study run's stored session carries it; the digit keys choose it.
#include <QWidget>
#include <functional>
#include <memory>
#include <optional>

#include "aramis/control/loop_timing.hpp"
#include "aramis/hal/simulated_pedals.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/sim/force_profile.hpp"
#include "aramis/teleop/script_player.hpp"
#include "aramis/teleop/teleop_session.hpp"
#include "panels/panel_context.hpp"
#include "setup_model.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QGroupBox;
class QHBoxLayout;
class QLabel;
class QLineEdit;
class QPushButton;
class QTimer;

namespace aramis::control {
class LiveConsole;
class TeleopLink;
class SkillTrigger;
struct SkillBinding;
}  // namespace aramis::control

namespace aramis::gui {

class MasterPad;
class OverlayLayer;
class PlotWidget;

// Where a session's masters and pedals come from: the set-up's running devices (the PHANToMs of links.phantoms,
// simulated ones driven by hand on the master pad; the pedal device and the pad's pedals), or a console script.
enum class MasterSource { Live, Script };

class OnlinePanel : public QWidget {
 public:
  explicit OnlinePanel(const PanelContext& context, QWidget* parent = nullptr);
  ~OnlinePanel() override;

  void setProgram(const std::string& name_or_path);
  const teleop::Program& program() const { return program_; }
  void setScript(const std::filesystem::path& file);  // docs/formats/console-script.md; switches to Script
  void setMasterSource(MasterSource source);          // not while a session runs
  MasterSource masterSource() const { return source_; }
  // The pad of the live console (pedal buttons and keys; a pad area per hand-driven master once a live session
  // started); the pedals it presses are pedals().
  MasterPad* masterPad() const { return pad_; }
  hal::MemoryFootPedals& pedals() { return pedals_; }
  // Live: the latest cycle of the running session (the panel polls it on its timer).
  std::optional<teleop::TeleopOutput> liveOutput() const;
  // The last live session's stylus-sample-to-joint-command latency (docs/teleop.md "The live console").
  std::optional<control::PeriodSummary> liveLatency() const { return latency_; }
  void setForceProfile(const std::string& spec);  // "" : no force measurement source
  teleop::ProgramOptions options() const;         // as the check boxes say
  void setOptions(const teleop::ProgramOptions& options);
  void setForceFeedback(bool on);  // also while running
  // The current-activity annotation (one of the program's activities; ConfigError otherwise), also while running.
  // The digit keys 0..9 choose the code of that number while the panel has the focus (not in a text field).
  void setActivity(int code);
  int activity() const { return activity_; }
  void setFeedbackAmplification(double gain);  // before a session (0..10)
  double feedbackAmplification() const;
  // A run of a study: the condition's program (its options included), written as `data_set`; once stored,
  // on_stored gets the stored trajectory and the run's activity annotation (once). ConfigError while a session
  // runs.
  void prepareRun(const teleop::Program& program, const std::string& data_set, RunStored on_stored);

  // Start: the session moves the instruments in; once they are in, the masters connect (the script's
  // startstop pedal, or at once when the script has none). Stop: retract; the session ends when they are out.
  void start();
  void stop();
  // The emergency-stop pedal: the session freezes and, with robots, the unit halts them and the servos go off.
  void emergencyStop();
  bool running() const { return session_ != nullptr || live_ != nullptr; }
  bool drivesRobots() const { return link_ != nullptr; }  // the running session streams to the robots
  teleop::SessionPhase phase() const;
  // Steps the running session by `seconds` of simulated time (what the timer does every 20 ms).
  void advance(double seconds);
  double time() const { return t_s_; }

  const io::Recording& run() const { return run_; }  // of the running or last session
  // The activity annotation over run(): each change of the code while operating, at the sample it applies to.
  const storage::ActivityTimeline& runActivity() const { return run_activity_; }
  std::optional<storage::Id> storedRun() const { return stored_; }
  // The last session's recording through the unit's recorder (write data, robots, a store URL): every robot
  // tick of every track.
  std::optional<RecordingSummary> recordedRun() const { return recorded_; }
  std::size_t cycles() const { return cycles_; }
  std::size_t collisionBlockedCycles() const { return blocked_; }
  PlotWidget* forcePlot() const { return force_plot_; }
  // The skill on the skill pedal of the running live session (null: none), the line the panel shows of it, and
  // the 3D overlay of its instantiated paths.
  const control::SkillTrigger* skillTrigger() const;
  QString skillStatus() const;
  const OverlayLayer& skillOverlay() const { return *skill_overlay_; }

 private:
  void buildUi();
  QFormLayout* sourceForm();
  QHBoxLayout* scriptRow();
  QGroupBox* optionsBox();
  void buildActivityAndAmplification();
  QHBoxLayout* buttonRow();
  void addActivityShortcuts();
  void record(const teleop::TeleopOutput& out, const teleop::ConsoleInput& in);
  void resetRun(const teleop::Program& program, bool plot_forces);
  void startLive(const teleop::Program& program);
  void pollLive();
  std::optional<control::SkillBinding> skillBinding(const teleop::Program& program);
  void pollSkill(const teleop::TeleopOutput& out);
  void rebuildPad();
  void showOverlay(const teleop::TeleopOutput& out,
                   const std::array<std::optional<kinematics::Vector3>, teleop::kMaxTracks>& gauge);
  void plot(double t, const teleop::TeleopOutput& out,
            const std::array<std::optional<kinematics::Vector3>, teleop::kMaxTracks>& gauge);
  void step(double t);
  void finish();
  void showPhase();

  PanelContext context_;
  teleop::Program program_;
  std::optional<teleop::ConsoleScript> script_;
  std::optional<sim::ForceProfile> forces_;
  model::SetUp session_setup_;  // the set-up of the running session: with the scene objects at its start
  std::unique_ptr<teleop::TeleopSession> session_;
  std::unique_ptr<teleop::ScriptConsole> console_;
  std::unique_ptr<control::TeleopLink> link_;
  hal::MemoryFootPedals pedals_{hal::consolePedals()};  // before live_: the loop reads it until live_ goes
  std::unique_ptr<control::LiveConsole> live_;
  std::unique_ptr<OverlayLayer> skill_overlay_;
  std::uint64_t skill_generation_ = 0;
  teleop::SkillState skill_state_ = teleop::SkillState::None;
  std::string skill_status_;
  QLabel* skill_label_ = nullptr;
  MasterSource source_ = MasterSource::Live;
  std::optional<control::PeriodSummary> latency_;
  std::array<std::optional<kinematics::Vector3>, teleop::kMaxTracks>
      last_gauge_{};                            // the scripted session's last forces
  const teleop::TeleopOutput* done_ = nullptr;  // the last cycle as the robots did it (valid until the next step)
  double t_s_ = 0.0, script_offset_s_ = 0.0, next_sample_s_ = 0.0;
  bool connected_ = false, stopping_ = false, last_startstop_ = false, estop_pending_ = false;
  bool plot_forces_ = false;  // the force plot has one series per track before the masters' ones
  int activity_ = 0;
  io::Recording run_;
  storage::ActivityTimeline run_activity_;
  std::optional<storage::Id> stored_;
  std::optional<RecordingSummary> recorded_;
  bool recording_ = false;
  RunStored on_stored_;
  void startUnitRecording(const teleop::Program& program);
  void stopUnitRecording();
  std::size_t cycles_ = 0, blocked_ = 0;

  QComboBox* program_box_ = nullptr;
  QLineEdit* script_edit_ = nullptr;
  QComboBox* masters_box_ = nullptr;
  QWidget* pad_holder_ = nullptr;
  MasterPad* pad_ = nullptr;
  QCheckBox* contacts_ = nullptr;
  QLineEdit* force_edit_ = nullptr;
  QCheckBox* simulation_only_ = nullptr;
  QCheckBox* collision_ = nullptr;
  QCheckBox* measure_ = nullptr;
  QCheckBox* feedback_ = nullptr;
  QDoubleSpinBox* amplification_ = nullptr;
  QCheckBox* write_ = nullptr;
  QLineEdit* data_set_ = nullptr;
  QComboBox* activity_box_ = nullptr;
  QPushButton* start_ = nullptr;
  QPushButton* stop_ = nullptr;
  QPushButton* estop_ = nullptr;
  QLabel* phase_ = nullptr;
  PlotWidget* force_plot_ = nullptr;
  QTimer* timer_ = nullptr;
};

}  // namespace aramis::gui
