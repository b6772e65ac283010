#pragma once
// Master-console scripts (formats.md 4): a recorded or scripted console, header
// `t,device,x,y,z,qw,qx,qy,qz,button`, `device` one of phantom-left,
// phantom-right or pedal-NAME (pose columns empty for pedals). A device's pose
// and a pedal's state hold until that device's next row. Read whole or not at
// all; errors name the file, the line and the problem.
#include <filesystem>
#include <string>
#include <vector>

#include "aramis/kinematics/frame.hpp"

namespace aramis::teleop {

struct ScriptEvent {
  double t_s = 0.0;
  std::string device;  // "phantom-right", "pedal-clutch", ...
  bool is_pedal = false;
  kin::Transform phantom_T_stylus = kin::Transform::Identity();  // mm, frame P (phantoms only)
  bool button = false;
  int line = 0;
};

struct ConsoleScript {
  std::vector<ScriptEvent> events;  // in time order (stable for equal times)
  double start_s() const { return events.empty() ? 0.0 : events.front().t_s; }
  double end_s() const { return events.empty() ? 0.0 : events.back().t_s; }
  bool hasPedal(const std::string& name) const;
};

// Throws io::CsvError. Times must not decrease.
ConsoleScript readConsoleScript(const std::filesystem::path& file);

}  // namespace aramis::teleop
