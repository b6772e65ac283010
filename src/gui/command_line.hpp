#pragma once
// Command line of the GUI application (docs/gui.md):
//   aramis [--setup NAME_OR_PATH] [--view VIEW] [--screenshot FILE.png] [--quit-after SECONDS]
//          [--stereo MODE] [--bench-frames N] [--console-bench SECONDS] [--offline] [--connect] [--help]
// Parsed without Qt so that --help and argument errors need no display.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "aramis/io/command_line.hpp"

namespace aramis::gui {

using UsageError = io::UsageError;  // parsed by io::CommandLine

// Coin3D stereo modes for the console's 3D screen (SoQtViewer::setStereoType).
enum class StereoMode { Off, Anaglyph, QuadBuffer, InterleavedRows, InterleavedColumns };
// "off", "anaglyph", "quad-buffer", "interleaved-rows", "interleaved-columns"; throws UsageError.
StereoMode parseStereoMode(const std::string& text);
const char* toString(StereoMode mode);

// What --screenshot and --bench-frames picture: the main window (overview), the endoscope's view (mono), or the
// endoscope's left and right images side by side.
enum class ViewChoice { Overview, Endoscope, EndoscopeStereo };
// "overview", "endoscope", "endoscope-stereo"; throws UsageError.
ViewChoice parseViewChoice(const std::string& text);
const char* toString(ViewChoice view);

struct GuiOptions {
  std::string setup = "default";                    // set-up name or file
  std::optional<std::filesystem::path> screenshot;  // PNG of the main window written before quitting
  std::optional<double> quit_after_s;               // quit this long after the start
  StereoMode stereo = StereoMode::Off;
  ViewChoice view = ViewChoice::Overview;  // endoscope*: the endoscope's view opens at the start
  std::optional<double> console_bench_s;   // a live session this long with the endoscope drawing: latency + frames
  std::optional<int> bench_frames;         // render this many endoscope frames, print their times (JSON), quit
  bool connect = false;                    // connect every device and switch the servos on at the start, without asking
  bool offline = false;                    // no simulated robot controllers: the models hold the set-up's home postures
  std::string db;  // store URL (docs/formats/database.md); empty: the embedded SQLite file, defaultStoreUrl()
  bool help = false;

  // When to quit: --quit-after, else shortly after the start when only a screenshot (or a benchmark) is asked for.
  std::optional<double> quitTime() const;
};

// sqlite:$XDG_DATA_HOME/aramis/aramis.sqlite (else ~/.local/share/..., else ./aramis.sqlite); the folder is
// created.
std::string defaultStoreUrl();

// args without the program name; throws UsageError.
GuiOptions parseCommandLine(const std::vector<std::string>& args);
std::string usage(const std::string& program);

}  // namespace aramis::gui
