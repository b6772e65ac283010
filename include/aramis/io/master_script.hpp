#pragma once
// The master-console script of formats.md 4 (a recorded or scripted console):
//   t,device,x,y,z,qw,qx,qy,qz,button
// device: phantom-left | phantom-right | pedal-NAME. Stylus poses in the PHANToM frame
// P (mm, unit quaternion); pedal rows leave x..qz empty. A row holds until the next row
// of the same device. Times strictly increase per device. Errors (io::CsvError) name
// the file, the line and the problem; a script is read whole or not at all.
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
  kin::Pose pose;  // frame P, when has_pose
  bool button = false;
};

std::vector<MasterScriptRow> readMasterScript(const std::filesystem::path& file);

// The rows of one device, in file order; a "pedal-NAME" device is also found by pedal name.
std::vector<MasterScriptRow> rowsOf(const std::vector<MasterScriptRow>& rows, const std::string& device);

}  // namespace aramis::io
