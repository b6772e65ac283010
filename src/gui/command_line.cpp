#include "command_line.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <utility>

#include "aramis/io/command_line.hpp"

namespace aramis::gui {

namespace {

constexpr double kScreenshotOnlyDelayS = 1.0;

constexpr std::pair<StereoMode, const char*> kStereoNames[] = {
    {StereoMode::Off, "off"},
    {StereoMode::Anaglyph, "anaglyph"},
    {StereoMode::QuadBuffer, "quad-buffer"},
    {StereoMode::InterleavedRows, "interleaved-rows"},
    {StereoMode::InterleavedColumns, "interleaved-columns"},
};

constexpr std::pair<ViewChoice, const char*> kViewNames[] = {
    {ViewChoice::Overview, "overview"},
    {ViewChoice::Endoscope, "endoscope"},
    {ViewChoice::EndoscopeStereo, "endoscope-stereo"},
};

constexpr int kMaxBenchFrames = 100000;

// A non-empty value of `name`, or nullopt when it is not given (`what` says what it names).
std::optional<std::string> nonEmpty(const io::CommandLine& cl, const std::string& name, const std::string& what) {
  const auto v = cl.get(name);
  if (v && v->empty()) throw UsageError("--" + name + " expects " + what);
  return v;
}

std::optional<double> seconds(const io::CommandLine& cl, const std::string& name) {
  if (!cl.has(name)) return std::nullopt;
  const double s = cl.number(name, 0.0);
  if (s < 0.0)
    throw UsageError("option --" + name + ": expects a non-negative number of seconds, got '" + *cl.get(name) + "'");
  return s;
}

void checkBenchmarks(const GuiOptions& options) {
  if (options.console_bench_s && options.view == ViewChoice::Overview)
    throw UsageError("--console-bench draws the endoscope's view: give --view endoscope or endoscope-stereo");
  if (options.console_bench_s && (options.bench_frames || options.quit_after_s || options.screenshot))
    throw UsageError("--console-bench quits by itself: no --bench-frames, --quit-after or --screenshot with it");
  if (options.bench_frames && options.view == ViewChoice::Overview)
    throw UsageError("--bench-frames measures the endoscope's view: give --view endoscope or endoscope-stereo");
}

}  // namespace

ViewChoice parseViewChoice(const std::string& text) {
  for (const auto& [view, name] : kViewNames)
    if (text == name) return view;
  throw UsageError("--view expects overview, endoscope or endoscope-stereo, not '" + text + "'");
}

const char* toString(ViewChoice view) {
  for (const auto& [v, name] : kViewNames)
    if (v == view) return name;
  return "overview";
}

StereoMode parseStereoMode(const std::string& text) {
  for (const auto& [mode, name] : kStereoNames)
    if (text == name) return mode;
  throw UsageError("--stereo expects off, anaglyph, quad-buffer, interleaved-rows or interleaved-columns, not '" +
                   text + "'");
}

const char* toString(StereoMode mode) {
  for (const auto& [m, name] : kStereoNames)
    if (m == mode) return name;
  return "off";
}

std::optional<double> GuiOptions::quitTime() const {
  if (quit_after_s) return quit_after_s;
  if (screenshot || bench_frames) return kScreenshotOnlyDelayS;
  return std::nullopt;
}

GuiOptions parseCommandLine(const std::vector<std::string>& args) {
  const io::CommandLine cl(
      args, {"setup", "screenshot", "stereo", "view", "bench-frames", "console-bench", "db", "quit-after"},
      {"offline", "connect"});
  if (!cl.positional().empty()) throw UsageError("unknown argument '" + cl.positional().front() + "'");
  GuiOptions options;
  options.help = cl.help();
  options.setup = nonEmpty(cl, "setup", "a set-up name or file").value_or(options.setup);
  if (const auto file = nonEmpty(cl, "screenshot", "a file name")) options.screenshot = *file;
  if (const auto mode = cl.get("stereo")) options.stereo = parseStereoMode(*mode);
  if (const auto view = cl.get("view")) options.view = parseViewChoice(*view);
  if (cl.has("bench-frames"))
    options.bench_frames = static_cast<int>(cl.integer("bench-frames", 0, 1, kMaxBenchFrames));
  if (cl.has("console-bench")) options.console_bench_s = cl.numberIn("console-bench", 0.0, 1.0, 600.0);
  options.offline = cl.flag("offline");
  options.connect = cl.flag("connect");
  options.db = nonEmpty(cl, "db", "a store URL (sqlite:PATH or mysql://...)").value_or("");
  options.quit_after_s = seconds(cl, "quit-after");
  checkBenchmarks(options);
  return options;
}

std::string defaultStoreUrl() {
  std::filesystem::path dir;
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) {
    dir = std::filesystem::path(xdg) / "aramis";
  } else if (const char* home = std::getenv("HOME"); home && *home) {
    dir = std::filesystem::path(home) / ".local" / "share" / "aramis";
  } else {
    return "sqlite:aramis.sqlite";
  }
  std::error_code ignored;  // an uncreatable folder shows up when the store is opened, naming the file
  std::filesystem::create_directories(dir, ignored);
  return "sqlite:" + (dir / "aramis.sqlite").string();
}

std::string usage(const std::string& program) {
  std::ostringstream os;
  os << "Usage: " << program << " [--setup NAME_OR_PATH] [--view VIEW] [--screenshot FILE.png] [--quit-after SECONDS]\n"
     << "       [--stereo MODE] [--bench-frames N] [--console-bench SECONDS] [--offline] [--connect] [--db URL]\n"
     << "ARAMIS four-arm surgical robot: simulation GUI.\n\n"
     << "  --setup NAME_OR_PATH   set-up to show: a name under models/setups/ or a file (default: default)\n"
     << "  --view VIEW            overview (default), endoscope or endoscope-stereo: with endoscope*\n"
     << "                         the endoscope's view opens (mono, or left | right side by side) and\n"
     << "                         --screenshot writes its image instead of the main window\n"
     << "  --screenshot FILE.png  write a picture of the main window (or of the --view) before quitting\n"
     << "                         (after --quit-after, else after " << kScreenshotOnlyDelayS << " s)\n"
     << "  --quit-after SECONDS   quit this long after the start\n"
     << "  --stereo MODE          stereo for the console's 3D screen: off, anaglyph, quad-buffer,\n"
     << "                         interleaved-rows, interleaved-columns (also in the View menu)\n"
     << "  --bench-frames N       render N frames of the endoscope's --view as fast as it can, print\n"
     << "                         their p50 / p99 frame times as JSON on stdout and quit\n"
     << "  --console-bench SECONDS a live session (two-arms-manual, the right master moved by hand on a\n"
     << "                         circle) for SECONDS while the endoscope's --view renders frame after\n"
     << "                         frame; prints the stylus-to-joint-command latency and the frame\n"
     << "                         times (p50 / p99) as JSON on stdout and quits\n"
     << "  --offline              do not start the simulated robot controllers: the robots hold the\n"
     << "                         set-up's home postures and commands take effect at once\n"
     << "  --connect              connect every device the set-up names and switch the servos on at\n"
     << "                         the start, without asking (a set-up whose devices are all simulated\n"
     << "                         always starts so; else the devices view connects them)\n"
     << "  --db URL               the store of recordings, key-frame plans and the knowledge base:\n"
     << "                         sqlite:PATH or mysql://USER@HOST/DB (default: sqlite: in the user's\n"
     << "                         data folder, " << defaultStoreUrl() << ")\n"
     << "  -h, --help             show this help\n\n"
     << "Exit status: 0 ok, 1 the screenshot could not be written, 2 bad arguments or set-up.\n";
  return os.str();
}

}  // namespace aramis::gui
