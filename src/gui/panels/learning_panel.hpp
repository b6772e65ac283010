#pragma once
// The trajectory and learning panel of thesis 3.4.5 (fig. 3.27): the recorded trajectories of the store in a
// table, the spline of the selected one in the 3D overlay (a Catmull-Rom spline through the low-passed tip path,
// skill::smoothPath, through the detected events once learned), Replay (the robots follow the recorded tips through
// trocar and robot IK), Get Primitives (the selected demonstrations are learned against the task off the GUI
// thread, with progress and cancel, and the accepted ones are saved into the knowledge base), the primitives
// table with multi-selection (the selected primitives are highlighted in the overlay) and their features, and
// Display hints: the detected events (clusters, grip changes, turning points) as markers and a list. The time
// line (DecompositionTimeline) shows why the shown demonstration was accepted or rejected: per learned track the
// events, the candidate ends the search weighed per tasklet, the chosen ends, and where a rejected search stopped.
#include <QWidget>
#include <map>
#include <memory>
#include <optional>

#include "aramis/skill/events.hpp"
#include "aramis/skill/learner.hpp"
#include "panels/overlay.hpp"
#include "panels/panel_context.hpp"
#include "panels/robot_execution_bar.hpp"

class QHBoxLayout;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QTableWidget;
class QTimer;

namespace aramis::gui {

class BackgroundTask;
class DecompositionTimeline;

struct LearnResult {
  storage::Id trajectory = 0;
  skill::LearnOutcome outcome;
  std::map<int, std::vector<skill::Event>> events;  // the hints (outcome.prepared's events)
  std::optional<storage::Id> demonstration;         // saved into the knowledge base
};

class LearningPanel : public QWidget {
 public:
  LearningPanel(const PanelContext& context, const std::string& task = "knot-tying", QWidget* parent = nullptr);
  ~LearningPanel() override;

  void refresh();  // re-reads the trajectory list from the store
  void setTask(const std::string& name_or_path);
  const skill::Task& task() const { return task_; }
  // Selects trajectories by store id (replaces the selection); the first one is shown in the overlay.
  void selectTrajectories(const std::vector<storage::Id>& ids);
  std::vector<storage::Id> selectedTrajectories() const;
  // Learns the selected trajectories in the background; null when nothing is selected.
  BackgroundTask* getPrimitives();
  bool learning() const { return job_ != nullptr; }
  const std::map<storage::Id, LearnResult>& results() const { return results_; }
  // Selects rows of the primitives table (multi-selection); the overlay highlights them.
  void selectPrimitives(const std::vector<int>& rows);
  void displayHints(bool on);
  void replay();
  void stopReplay();
  bool replaying() const;
  // Teach-In on the robots: the shown recording through the planner's checks, run by the bar.
  std::optional<trajectory::PlanCheck> replayPlan(std::string& why) const;
  RobotExecutionBar* robotBar() const { return robots_; }

  QTableWidget* trajectoryTable() const { return trajectories_; }
  QTableWidget* primitiveTable() const { return primitives_; }
  QString hintsText() const;
  // The time line of the shown trajectory's result, the summary under it (accepted, or the rejection's reason)
  // and the explanation of the last thing clicked on it.
  DecompositionTimeline* timeline() const { return timeline_; }
  QString whyText() const;
  QString timelineDetail() const;
  const OverlayLayer& overlay() const { return *overlay_; }

 private:
  void buildUi();
  void buildTables();
  QWidget* timelineBox();
  QHBoxLayout* buttonRow();
  void showRecording(storage::Id id);
  void showPrimitives(storage::Id id);
  void showTimeline();  // the shown trajectory's result (or its empty lanes) on the time line
  void redrawOverlay();
  // The spline of a track over [t0, t1] (skill::smoothPath through the low-passed track, the events kept).
  std::vector<kinematics::Vector3> spline(int track, double t0, double t1) const;
  void replayStep();
  void learned(bool cancelled, const std::shared_ptr<std::vector<LearnResult>>& out);

  PanelContext context_;
  skill::Task task_;
  std::unique_ptr<OverlayLayer> overlay_;
  std::optional<storage::Id> shown_;
  io::Recording recording_;  // the shown trajectory
  RobotExecutionBar* robots_ = nullptr;
  std::map<int, skill::Signal> signals_;  // its tracks, low-passed on a uniform grid
  std::map<storage::Id, LearnResult> results_;
  bool hints_ = false;
  BackgroundTask* job_ = nullptr;
  double replay_t_ = 0.0;
  std::map<int, kinematics::ArmJoints> replay_joints_;
  std::map<int, kinematics::ArmKinematics> kinematics_;  // of every track of the set-up

  QTableWidget* trajectories_ = nullptr;
  QTableWidget* primitives_ = nullptr;
  QLineEdit* task_edit_ = nullptr;
  QPlainTextEdit* features_ = nullptr;
  QLabel* hints_label_ = nullptr;
  DecompositionTimeline* timeline_ = nullptr;
  QLabel* why_ = nullptr;
  QLabel* timeline_detail_ = nullptr;
  QLabel* status_ = nullptr;
  QTimer* replay_timer_ = nullptr;
};

}  // namespace aramis::gui
