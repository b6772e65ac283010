#pragma once
// The master-console script of docs/formats/console-script.md (a recorded or scripted console):
//   t,device,x,y,z,qw,qx,qy,qz,button
// device: phantom-left | phantom-right | pedal-NAME | activity. Stylus poses in the
// PHANToM frame P (mm, unit quaternion); pedal and activity rows leave x..qz empty.
// `button` is 0/1, except on `activity` rows, where it holds the current-activity
// annotation (thesis 3.4.1, fig. 3.19): a whole number >= 0 (0 = none), one of the
// program's activity codes. A row holds until the next row of the same device. Times
// strictly increase per device. Errors (io::CsvError) name the file, the line and the
// problem; a script is read whole or not at all. This is the one reader of the format:
// the simulated PHANToM and pedals (hal) and the script player (teleop) both use it.
#include <filesystem>
#include <string>
#include <vector>

#include "aramis/kinematics/frame.hpp"

namespace aramis::io {

struct MasterScriptRow {
  int line = 0;
  double t_s = 0.0;
  std::string device;  // "phantom-right", "pedal-clutch", ...
  bool has_pose = false;
  kinematics::Pose pose;  // frame P, when has_pose
  bool button = false;
  bool is_pedal = false;     // device "pedal-NAME"
  bool is_activity = false;  // device "activity"
  int activity = 0;          // the annotation of an activity row
};

std::vector<MasterScriptRow> readMasterScript(const std::filesystem::path& file);
// The rows in time order, stable for equal times (the order a player applies them in).
std::vector<MasterScriptRow> timeOrdered(std::vector<MasterScriptRow> rows);

// The rows of one device, in file order; a "pedal-NAME" device is also found by pedal name.
std::vector<MasterScriptRow> rowsOf(const std::vector<MasterScriptRow>& rows, const std::string& device);

}  // namespace aramis::io
