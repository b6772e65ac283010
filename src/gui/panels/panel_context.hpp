#pragma once
// What every panel of the GUI (key-frame editor, trajectory & learning panel, task editor, online GUI) is built
// from: the set-up, the store (recordings, key-frame plans, knowledge base), the overlay group of the 3D view for
// previews, and the hooks through which the main window shows what a panel computes. Panels never reach into the
// main window: the hooks are plain functions, any of them may be empty (tests, a panel shown on its own).
#include <functional>
#include <optional>
#include <string>

#include "aramis/collision/scene_objects.hpp"
#include "aramis/kinematics/arm_kinematics.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/storage/session_import.hpp"
#include "aramis/storage/store.hpp"

class QHBoxLayout;
class QLineEdit;
class QString;
class QWidget;
class SoSeparator;

namespace aramis::gui {

struct ConsoleOverlay;

class SetUpModel;

// What a console run hands on once it is stored (OnlinePanel::prepareRun, StudyPanel): the stored trajectory and
// the current-activity annotation the operator chose during the run, in the trajectory's time.
using RunStored = std::function<void(storage::Id trajectory, const storage::ActivityTimeline& activity)>;

struct PanelContext {
  const model::SetUp& setup;
  storage::Store& store;
  // Group of the 3D view that previews go into (trajectory lines, event hints); may be null.
  SoSeparator* overlay = nullptr;
  // Moves the track's robot and instrument in the 3D view (preview and replay; the model, not the robot).
  std::function<void(int track, const kinematics::ArmJoints& joints)> show_joints;
  // The pose of the track's tip frame V in the 3D view now (a new key-frame takes it); empty: the home tip.
  std::function<std::optional<kinematics::Pose>(int track)> current_tip;
  // A line for the status bar.
  std::function<void(const std::string& message)> status;
  // The main window's robots: the online panel drives their ControlUnit (nullptr or no unit: simulation only).
  SetUpModel* robots = nullptr;
  // The user's scene objects now (the scene browser's, collision/scene_objects.hpp); empty or null: none. The
  // checks a panel runs (key-frame check, skill apply, a console run's collision blocking) add them to the
  // set-up's scene (docs/gui.md "The scene objects are collision obstacles").
  std::function<const collision::SceneObjects*()> scene_objects = nullptr;
  // The store's URL (unmasked) for a recorder of its own (the unit's recorder of a console session); empty: the
  // session is stored only through the trajectory import when it ends.
  std::string store_url = {};
  // Draws the console's state over the endoscope view (docs/gui.md "Overlays"); empty: no view.
  std::function<void(const ConsoleOverlay&)> show_overlay = nullptr;
  // The state of a plan or skill running on the robots, for the same overlay ("" : none runs).
  std::function<void(const std::string&)> show_run_state = nullptr;

  void showJoints(int track, const kinematics::ArmJoints& joints) const {
    if (show_joints) show_joints(track, joints);
  }
  void say(const std::string& message) const {
    if (status) status(message);
  }
  void showRunState(const std::string& state) const {
    if (show_run_state) show_run_state(state);
  }
  // scene_objects() or nullptr.
  const collision::SceneObjects* sceneObjects() const { return scene_objects ? scene_objects() : nullptr; }
  // The set-up with the scene objects in its scene.
  model::SetUp setupWithSceneObjects() const;
  // current_tip, or the tip at the track's home posture.
  kinematics::Pose tipOf(int track) const;
};

// Runs a panel's action (a button, a field's edit): what it throws is shown in a warning box titled `what` (over
// `parent`), not thrown into Qt's event loop. True when it succeeded.
bool guarded(QWidget* parent, const QString& what, const std::function<void()>& action);

// "Task [edit] [Use task]" of the panels that work on a task (docs/formats/task.md): the button calls `use` with the
// edit's text, guarded (a refusal titled "Task").
QHBoxLayout* taskRow(QWidget* panel, QLineEdit* edit, const std::function<void(const QString&)>& use);

// "[edit] [...]": the button opens a file dialog (`title`, `filter`) and calls `chosen` with the file picked.
QHBoxLayout* fileRow(QWidget* panel, QLineEdit* edit, const QString& title, const QString& filter,
                     const std::function<void(const QString&)>& chosen);

}  // namespace aramis::gui
