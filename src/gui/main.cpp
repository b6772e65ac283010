// aramis: the Qt/Coin3D GUI of the ARAMIS four-arm surgical robot. On start it runs the default simulated
// set-up for real (one simulated robot controller per track behind the ControlUnit, the console's
// simulated PHANToMs); docs/gui.md for the command line.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <Inventor/Qt/SoQt.h>
#include <QApplication>
#include <QTimer>
#include <algorithm>
#include <cmath>

#include "aramis/model/setup.hpp"
#include "aramis/storage/store.hpp"
#include "command_line.hpp"
#include "console_bench.hpp"
#include "endoscope_view.hpp"
#include "main_window.hpp"
#include "panel_docking.hpp"
#include "room_setup_model.hpp"

namespace {

constexpr int kExitScreenshotFailed = 1;
constexpr int kExitUsage = 2;

using Clock = std::chrono::steady_clock;

// The set-up's devices: started at once when every one is simulated (or with --connect), else left for the
// devices view to connect; with --offline, or when a simulated set-up cannot start, the offline model.
std::unique_ptr<aramis::gui::SetUpModel> makeModel(const aramis::model::SetUp& setup,
                                                   const aramis::gui::GuiOptions& options,
                                                   const std::vector<aramis::gui::ConsolePlacement>& console) {
  if (!options.offline) {
    const bool simulated = aramis::gui::RoomSetUpModel::allSimulated(setup);
    try {
      return std::make_unique<aramis::gui::RoomSetUpModel>(setup, console, simulated || options.connect);
    } catch (const std::exception& e) {
      if (!simulated) {
        std::cerr << "aramis: " << e.what() << "; connect the devices in the devices view\n";
        return std::make_unique<aramis::gui::RoomSetUpModel>(setup, console, false);
      }
      std::cerr << "aramis: the simulated set-up did not start (" << e.what() << "); showing it offline\n";
    }
  }
  return std::make_unique<aramis::gui::OfflineSetUpModel>(setup, console);
}

// The endoscope's view of --view endoscope / endoscope-stereo (side by side); null for the overview.
aramis::gui::EndoscopeView* openRequestedView(aramis::gui::MainWindow& window, aramis::gui::ViewChoice view) {
  if (view == aramis::gui::ViewChoice::Overview) return nullptr;
  aramis::gui::EndoscopeView* endo = window.openEndoscopeView();
  if (!endo->hasCamera()) std::cerr << "aramis: the set-up has no camera instrument: the endoscope's view is empty\n";
  if (view == aramis::gui::ViewChoice::EndoscopeStereo && endo->hasCamera() &&
      !endo->setMode(aramis::gui::EndoscopeMode::SideBySide))
    std::cerr << "aramis: the endoscope has no stereo_baseline: its view stays mono\n";
  return endo;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto at = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(at, 1, v.size()) - 1];
}

// --bench-frames: the endoscope's frame times as one JSON object on stdout.
void printBench(aramis::gui::EndoscopeView& endo, int frames) {
  const std::string renderer = endo.glRenderer();
  const std::vector<double> ms = endo.benchFrames(frames);
  const double p50 = percentile(ms, 0.5), p99 = percentile(ms, 0.99);
  const QSize eye = endo.eyeSize();
  std::printf(
      "{\"view\": \"endoscope\", \"mode\": \"%s\", \"frames\": %zu, \"eye_width\": %d, \"eye_height\": %d, "
      "\"p50_ms\": %.3f, \"p99_ms\": %.3f, \"fps_at_p50\": %.1f, \"renderer\": \"%s\"}\n",
      aramis::gui::toString(endo.mode()), ms.size(), eye.width(), eye.height(), p50, p99, p50 > 0 ? 1000.0 / p50 : 0.0,
      renderer.c_str());
  std::fflush(stdout);
}

// At --quit-after: the benchmark, the screenshot (of the main window or of the endoscope's view), then quit.
int finish(aramis::gui::MainWindow& window, aramis::gui::EndoscopeView* endo, const aramis::gui::GuiOptions& options) {
  int exit_code = 0;
  window.updateGUI();
  if (options.bench_frames && endo != nullptr) printBench(*endo, *options.bench_frames);
  if (options.screenshot) {
    const QImage picture = endo != nullptr ? endo->grabFrame() : window.screenshot();
    if (picture.isNull() || !picture.save(QString::fromStdString(options.screenshot->string()), "PNG")) {
      std::cerr << "aramis: could not write the screenshot " << *options.screenshot << "\n";
      exit_code = kExitScreenshotFailed;
    }
  }
  return exit_code;
}

int runGui(int argc, char** argv, const aramis::model::SetUp& setup, const aramis::gui::GuiOptions& options,
           const std::vector<aramis::gui::ConsolePlacement>& console, aramis::storage::Store& store,
           Clock::time_point started) {
  SoQt::init(argc, argv, "aramis", "Aramis");
  int exit_code = 0;
  {
    aramis::gui::MainWindow window(makeModel(setup, options, console));
    aramis::gui::dockPanels(window, store, options.db.empty() ? aramis::gui::defaultStoreUrl() : options.db);
    if (options.stereo != aramis::gui::StereoMode::Off && !window.setStereo(options.stereo))
      std::cerr << "aramis: stereo mode " << aramis::gui::toString(options.stereo)
                << " is not available with this display; stereo is off\n";
    window.show();
    aramis::gui::EndoscopeView* endo = openRequestedView(window, options.view);
    QTimer::singleShot(0, &window, [&] {
      const double ready_s = std::chrono::duration<double>(Clock::now() - started).count();
      std::fprintf(stderr, "aramis: ready in %.2f s (%s)\n", ready_s, window.model().status().c_str());
    });
    if (options.console_bench_s && endo != nullptr) {
      aramis::gui::startConsoleBench(window, *endo, *options.console_bench_s, [&](int code) {
        exit_code = code;
        QApplication::quit();
      });
    }
    if (const auto quit_s = options.quitTime()) {
      QTimer::singleShot(static_cast<int>(*quit_s * 1000.0), &window, [&] {
        exit_code = finish(window, endo, options);
        QApplication::quit();
      });
    }
    SoQt::mainLoop();
  }
  SoQt::done();
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  const Clock::time_point started = Clock::now();
  const std::string program = argc > 0 ? argv[0] : "aramis";
  aramis::gui::GuiOptions options;
  try {
    options = aramis::gui::parseCommandLine(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const aramis::gui::UsageError& e) {
    std::cerr << "aramis: " << e.what() << "\nTry '" << program << " --help'.\n";
    return kExitUsage;
  }
  if (options.help) {
    std::cout << aramis::gui::usage(program);
    return 0;
  }
  aramis::model::SetUp setup;
  std::vector<aramis::gui::ConsolePlacement> console;
  std::unique_ptr<aramis::storage::Store> store;
  try {
    setup = aramis::model::SetUp::loadNamed(options.setup);
    console = aramis::gui::loadConsole();
  } catch (const std::exception& e) {
    std::cerr << "aramis: cannot load set-up '" << options.setup << "': " << e.what() << "\n";
    return kExitUsage;
  }
  const std::string db = options.db.empty() ? aramis::gui::defaultStoreUrl() : options.db;
  try {
    store = aramis::storage::openStore(db);
  } catch (const std::exception& e) {
    std::cerr << "aramis: cannot open the store: " << e.what() << "\n";
    return kExitUsage;
  }
  return runGui(argc, argv, setup, options, console, *store, started);
}
