#pragma once
// "Applying a learned skill with its preview" (thesis 3.4.5, fig. 3.27; 5.7.4-5.7.6): a task file and the
// knowledge the store holds for it, a scene (docs/formats/scene.md) taken from the set-up as it stands (every task
// track's tip frame V now, through PanelContext::tipOf) or loaded from a SCENE.json with its obstacles, and
// skill::Instantiator run off the GUI thread (BackgroundTask: progress per virtual-obstacle map, cancel between
// maps); the scene browser's objects join whichever scene as obstacles and collision boxes (appliedScene). The
// result: each track's instantiated tip path and the fluid paths in the 3D overlay, the scene obstacles as spheres, the
// primitives table and the duration / timing summary, and a playback that moves the robots and instruments of the 3D
// view along the skill through trocar and robot IK (like Replay). A refusal shows the instantiator's reason (track,
// tasklet, cause). "Save skill" writes the skill in format 1 (io::writeTrajectoryCsv, atomic).
#include <QWidget>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "aramis/model/scene.hpp"
#include "aramis/skill/instantiation.hpp"
#include "background_task.hpp"
#include "panels/overlay.hpp"
#include "panels/panel_context.hpp"
#include "panels/robot_execution_bar.hpp"

class QHBoxLayout;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QTableWidget;
class QTimer;
class QVBoxLayout;

namespace aramis::gui {

class SkillApplyPanel : public QWidget {
 public:
  explicit SkillApplyPanel(const PanelContext& context, const std::string& task = "knot-tying",
                           QWidget* parent = nullptr);
  ~SkillApplyPanel() override;
  SkillApplyPanel(const SkillApplyPanel&) = delete;
  SkillApplyPanel& operator=(const SkillApplyPanel&) = delete;

  // Throws ConfigError (file and key named) for a task or scene that does not load; the panel keeps the old.
  void setTask(const std::string& name_or_path);
  void loadScene(const std::filesystem::path& file);
  // The scene of the set-up now: each task track's current tip (closed grip where the task starts closed) and
  // the obstacles of the last loaded scene.
  void sceneFromSetup();
  const skill::Task& task() const { return task_; }
  const std::optional<model::Scene>& scene() const { return scene_; }
  // What apply() instantiates: scene() with the scene objects of now (PanelContext::scene_objects) as box
  // obstacles no tip may enter and as collision boxes of its set-up (robot links and instruments are tested
  // against them); nullopt without a scene.
  std::optional<model::Scene> appliedScene() const;
  // Demonstrations the store holds for the task (re-read by refresh()).
  int demonstrations() const { return demonstrations_; }
  void refresh();

  // Starts the instantiation in the background; null when one runs, no scene is set or nothing is learned
  // (message() says which).
  BackgroundTask* apply();
  bool applying() const { return job_ != nullptr; }
  void cancel();
  const std::optional<skill::SkillResult>& result() const { return result_; }
  QString message() const;  // the summary or the refusal shown

  // Playback of the skill in the 3D view (PanelContext::showJoints) from its start, at real time.
  void play();
  void stopPlay();
  bool playing() const;
  double playTime() const { return play_t_; }
  // The joints shown last per track (the IK of the skill at playTime()).
  const std::map<int, kinematics::ArmJoints>& shownJoints() const { return play_joints_; }

  bool saveSkill(const std::filesystem::path& file);  // format 1; false (message()) when there is no skill
  // The applied skill as a checked plan for the robots (empty with `why`); run by robotBar().
  std::optional<trajectory::PlanCheck> executionPlan(std::string& why) const;
  RobotExecutionBar* robotBar() const { return robots_; }

  QTableWidget* primitiveTable() const { return primitives_; }
  const OverlayLayer& overlay() const { return *overlay_; }

 private:
  void buildUi();
  QHBoxLayout* sceneRow();
  QHBoxLayout* runRow();
  void buildResults(QVBoxLayout* layout);
  void showScene();
  void applied(BackgroundTask::Outcome outcome, const QString& error, const std::shared_ptr<skill::SkillResult>& out);
  void showResult();
  void playStep();
  void say(const QString& text, bool refusal = false);

  PanelContext context_;
  skill::Task task_;
  std::unique_ptr<OverlayLayer> overlay_;
  std::optional<model::Scene> scene_;
  std::vector<model::SceneObstacle> obstacles_;  // of the last loaded scene
  std::optional<model::Scene> applied_;          // what the last apply() instantiated (appliedScene() then)
  int demonstrations_ = 0;
  std::optional<skill::SkillResult> result_;
  RobotExecutionBar* robots_ = nullptr;
  BackgroundTask* job_ = nullptr;
  double play_t_ = 0.0;
  std::map<int, kinematics::ArmJoints> play_joints_;

  QLineEdit* task_edit_ = nullptr;
  QLineEdit* scene_edit_ = nullptr;
  QLabel* knowledge_label_ = nullptr;
  QLabel* scene_label_ = nullptr;
  QPushButton* apply_button_ = nullptr;
  QPushButton* cancel_button_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QTableWidget* primitives_ = nullptr;
  QLabel* summary_ = nullptr;
  QTimer* play_timer_ = nullptr;
};

}  // namespace aramis::gui
