#pragma once
// What the endoscope view draws over the surgeon's image (EndoscopeView::setOverlay, docs/gui.md "Overlays"):
// which master drives which arm with its snap state and alignment, the forces, the emergency stop and a skill
// run. Plain data without Qt or Coin, so that it can be filled from a teleop::TeleopOutput (snap[i] ->
// snap_state via teleop::toString, alignment_error_rad[i], master_force_n[i].norm(), the program's master to
// track binding) or from anything else.
#include <map>
#include <string>
#include <vector>

namespace aramis::gui {

struct MasterOverlay {
  std::string device;                    // the master's name, e.g. "phantom-left"
  int track = 0;                         // the track it drives, 0: none
  std::string snap_state;                // e.g. "engaged", "aligning" (teleop::toString(SnapState))
  double alignment_error_rad = 0.0;      // snap mode's orientation error between stylus and instrument
  double alignment_threshold_rad = 0.0;  // below it the master engages (teleop::SnapParams)
  double force_n = 0.0;                  // the force fed back to the operator's hand
};

struct ConsoleOverlay {
  std::vector<MasterOverlay> masters;
  std::map<int, double> instrument_force_n;  // per track, measured at the instrument; a track without: not shown
  bool estop = false;                        // an emergency stop is in force
  std::string skill_run;                     // the state of a skill run (free text); empty: none runs
};

// The alignment cue's colour: green below the threshold, amber up to twice it, red beyond.
enum class AlignmentCue { Aligned, Near, Far };
inline AlignmentCue alignmentCue(const MasterOverlay& m) {
  if (m.alignment_error_rad < m.alignment_threshold_rad) return AlignmentCue::Aligned;
  if (m.alignment_error_rad < 2.0 * m.alignment_threshold_rad) return AlignmentCue::Near;
  return AlignmentCue::Far;
}

}  // namespace aramis::gui
