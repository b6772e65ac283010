#pragma once
// The key-frame editor of thesis 3.4.4 (fig. 3.25) with the trajectory display of fig. 3.26: per track of the
// set-up a key-frame plan (trajectory::KeyFramePlan) on a timeline; add, delete and move key-frames; include or leave
// out each robot; interpolation (spline, linear) and mode (stop, non-stop) per track; save and load key-frame
// files (docs/formats/keyframes.md), save plans to the store and insert stored parts into the plan
// (trajectory::insertPart). Preview runs the PlanChecker (the set-up's scene with the scene browser's objects,
// PanelContext::scene_objects) over the included plans: its message (reach, collision, speed limits with the time a
// segment needs more) is shown, the tip paths go into the 3D overlay, the robots follow the sampled joints through
// PanelContext::show_joints, and the tip speed of every track is plotted against the limit.
#include <QWidget>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "aramis/trajectory/plan_checker.hpp"
#include "panels/keyframe_timeline.hpp"
#include "panels/overlay.hpp"
#include "panels/panel_context.hpp"
#include "panels/robot_execution_bar.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QHBoxLayout;
class QLabel;
class QPushButton;
class QTimer;

namespace aramis::gui {

class PlotWidget;

class KeyFrameEditor : public QWidget {
 public:
  // `planning`: the planning settings (models/planning/NAME.json or a path).
  explicit KeyFrameEditor(const PanelContext& context, const std::string& planning = "default",
                          QWidget* parent = nullptr);
  ~KeyFrameEditor() override;

  // ---- editing (what the buttons and the timeline do) ----
  void setEditTrack(int track);
  int editTrack() const { return edit_track_; }
  void setIncluded(int track, bool included);
  bool included(int track) const { return included_.count(track) > 0; }
  void setInterpolation(trajectory::Interpolation interpolation);  // of the edit track
  void setMode(trajectory::Mode mode);
  // A key-frame at time t with the track's current tip pose (PanelContext::tipOf) and the grip of the spin box;
  // a key-frame already at t (within 1 ms) is replaced. Returns its index.
  std::size_t addKeyFrame(double t_s);
  std::size_t addKeyFrame(int track, const trajectory::KeyFrame& keyframe);
  void deleteKeyFrame(const KeyFrameRef& ref);
  // Moves a key-frame in time, kept 10 ms clear of its neighbours. Returns the time it got.
  double moveKeyFrame(const KeyFrameRef& ref, double t_s);
  void select(std::optional<KeyFrameRef> ref);
  const std::map<int, trajectory::KeyFramePlan>& plans() const { return plans_; }
  // The program of the included tracks that have key-frames.
  trajectory::KeyFrameProgram program() const;

  // ---- files and store ----
  void save(const std::filesystem::path& file) const;  // throws std::runtime_error / ConfigError
  void load(const std::filesystem::path& file);        // replaces the plans of the file's tracks
  storage::Id saveToStore(const std::string& name);
  // Inserts the key-frames of a stored plan's track (the edit track's, else its first) with from <= t <= to at
  // `at_s` into the edit track (trajectory::insertPart). Throws ConfigError when the result is no valid plan.
  void insertFromStore(storage::Id plan, double from_s, double to_s, double at_s, double gap_s);
  void refreshStoredPlans();

  // ---- preview ----
  // Checks the program; false when it does not pass (message() says why). Shows the paths and the speed profile.
  bool preview();
  const std::optional<trajectory::PlanCheck>& lastCheck() const { return check_; }
  QString message() const;
  // Puts the robots at the sampled posture nearest to t (the preview must have run).
  void showAt(double t_s);
  void play();  // runs showAt along the preview at real time
  // Runs the checked plan on the main window's robots (docs/gui-panels.md "Running on the robots").
  RobotExecutionBar* robotBar() const { return robots_; }
  bool playing() const;
  const OverlayLayer& overlay() const { return *overlay_; }
  PlotWidget* speedPlot() const { return speed_plot_; }
  KeyFrameTimeline* timeline() const { return timeline_; }

 private:
  void buildUi();
  QHBoxLayout* topRow();
  QHBoxLayout* robotsRow();
  QHBoxLayout* editRow();
  QGroupBox* fieldsBox();
  QHBoxLayout* runRow();
  QWidget* buildFileRow();
  QWidget* buildInsertRow();
  void refreshTimeline();
  void refreshFields();
  void applyFields();
  void showPaths(const trajectory::PlanCheck& check);
  void plotSpeeds(const trajectory::PlanCheck& check);
  void report(const QString& text, bool problem);
  trajectory::KeyFramePlan& editPlan();
  void syncSceneObjects();  // the checker with the scene objects of now (rebuilt when they changed)

  PanelContext context_;
  trajectory::PlanChecker checker_;
  std::uint64_t scene_revision_ = 0;               // of the scene objects the checker has
  std::map<int, trajectory::KeyFramePlan> plans_;  // every track of the set-up
  std::set<int> included_;
  int edit_track_ = 1;
  std::optional<KeyFrameRef> selection_;
  std::optional<trajectory::PlanCheck> check_;
  RobotExecutionBar* robots_ = nullptr;
  std::unique_ptr<OverlayLayer> overlay_;
  double play_t_ = 0.0;
  bool updating_ = false;  // fields are being filled from the model

  KeyFrameTimeline* timeline_ = nullptr;
  PlotWidget* speed_plot_ = nullptr;
  QComboBox* track_box_ = nullptr;
  QComboBox* interpolation_box_ = nullptr;
  QComboBox* mode_box_ = nullptr;
  std::map<int, QCheckBox*> include_boxes_;
  QDoubleSpinBox* new_time_ = nullptr;
  QDoubleSpinBox* kf_time_ = nullptr;
  QDoubleSpinBox* kf_pos_[3] = {nullptr, nullptr, nullptr};
  QDoubleSpinBox* kf_grip_ = nullptr;
  QComboBox* stored_box_ = nullptr;
  QDoubleSpinBox* insert_from_ = nullptr;
  QDoubleSpinBox* insert_to_ = nullptr;
  QDoubleSpinBox* insert_at_ = nullptr;
  QDoubleSpinBox* insert_gap_ = nullptr;
  QLabel* message_ = nullptr;
  QTimer* play_timer_ = nullptr;
};

}  // namespace aramis::gui
