#pragma once
// Teleoperation programs (thesis 3.4.1: "pre-assembled settings"), as data in
// models/programs/*.json (docs/formats/program.md): which master drives which
// manipulators (in snap-mode order), what each pedal does, the camera, the
// options of the online GUI (fig. 3.19) and the mapping, tremor, force-feedback
// and snap-mode parameters.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "aramis/model/json_reader.hpp"
#include "aramis/teleop/force_feedback.hpp"
#include "aramis/teleop/master_slave_mapping.hpp"
#include "aramis/teleop/skill_execution.hpp"
#include "aramis/teleop/snap_mode.hpp"
#include "aramis/teleop/tremor_canceller.hpp"
#include "aramis/teleop/virtual_contacts.hpp"

namespace aramis::teleop {

// What a pedal does in a session (ConsoleInput::pedals is indexed by it).
enum PedalRole : int { kStartStop = 0, kClutch = 1, kOffset = 2, kEstop = 3, kSnap = 4, kSkill = 5, kPedalRoles = 6 };
// The program file's role names (docs/formats/program.md, key `pedals`): startstop, clutch, offset, estop, snap, skill.
std::optional<PedalRole> pedalRole(const std::string& name);
const char* toString(PedalRole role);

struct MasterConnection {
  std::string master;       // "phantom-right", "phantom-left"
  std::vector<int> tracks;  // manipulators it may drive, in switching order
  int first_track = 0;      // driven after start
};

enum class CameraMode { Fixed, Operator, Follow };
const char* toString(CameraMode m);

struct CameraSettings {
  int track = 0;  // 0: no camera manipulator in this program
  CameraMode mode = CameraMode::Fixed;
  // Follow (docs/teleop.md "Camera follow"): the camera re-aims when a driven tip comes within `follow_margin_deg`
  // of the edge of the endoscope's view cone (its instrument's field_of_view) and stops once both tips lie
  // `follow_deadband_deg` further inside, aimed at their midpoint; it never comes closer than
  // `follow_distance_mm` to the midpoint, turns at most `follow_turn_deg_s` about the port and moves along its
  // shaft at most `follow_speed_mm_s`.
  double follow_margin_deg = 10.0;
  double follow_deadband_deg = 8.0;
  double follow_distance_mm = 60.0;
  double follow_turn_deg_s = 60.0;
  double follow_speed_mm_s = 100.0;
};

// The check boxes of the online GUI (fig. 3.19).
struct ProgramOptions {
  bool simulation_only = false;
  bool collision_detection = true;
  bool measure_forces = false;
  bool force_feedback = false;  // switchable while running
  bool write_data = false;
  bool virtual_contacts = false;  // the scene's obstacles and the patient's surface felt at the masters (switchable)
  std::string data_set;           // name of the recording when write_data
};

// The learned skill on the `skill` pedal (docs/teleop.md "The knot on a foot switch"): the task whose knowledge
// is instantiated at the instruments' poses, and how the run releases on force.
struct SkillSettings {
  std::string task;  // a task name or file (models/tasks); "" : the skill pedal does nothing
  SkillExecutionParams execution;
  double start_tolerance_mm = 0.5;  // confirming needs every plan track within this of its first sample
};

struct Program {
  std::string name;
  std::vector<MasterConnection> connections;
  std::map<std::string, std::string> pedals;  // role (startstop, clutch, offset, estop, snap, skill) -> pedal name
  CameraSettings camera;
  ProgramOptions options;
  MappingParams mapping;
  TremorFilterParams tremor;
  ForceFeedbackParams force_feedback;
  SnapParams snap;
  VirtualContactParams contacts;
  SkillSettings skill;
  double move_in_s = 2.0;                 // duration of the move into the situs (and of the retraction)
  double retract_depth_mm = 60.0;         // retracted posture: the tip this far beyond the port, on the shaft line
  std::map<int, std::string> activities;  // current-activity annotation codes (3.4.1)

  const MasterConnection* connectionOf(const std::string& master) const;
  std::string pedal(const std::string& role) const;  // the pedal name for a role ("" if none)

  // Throws ConfigError naming the file and key.
  static Program load(const std::filesystem::path& file);
  // The same from a parsed document (a program file with a study condition's keys merged in); the reader's
  // context names it in messages.
  static Program parse(const model::JsonReader& root);
  // "two-arms-manual" or a path.
  static Program loadNamed(const std::string& name_or_path);
  // The named program file with `patch` merged in (RFC 7386 merge patch: an object merges key by key, anything
  // else replaces), checked as a program file; messages name the file and `what` (e.g. the study condition).
  static Program loadNamedWithPatch(const std::string& name_or_path, const nlohmann::json& patch,
                                    const std::string& what);
};

}  // namespace aramis::teleop
