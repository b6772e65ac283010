// aramis: the Qt/Coin3D GUI of the ARAMIS four-arm surgical robot. On start it runs the default simulated
// set-up for real (one simulated robot controller per track behind the ControlUnit, the console's
// simulated PHANToMs); formats.md 6 and docs/gui.md for the command line.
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

#include "aramis/model/setup.hpp"
#include "aramis/storage/store.hpp"
#include "command_line.hpp"
#include "main_window.hpp"
#include "panel_docking.hpp"
#include "room_setup_model.hpp"

namespace {

constexpr int kExitScreenshotFailed = 1;
constexpr int kExitUsage = 2;

using Clock = std::chrono::steady_clock;

// The set-up's devices: started at once when every one is simulated (or with --connect), else left for the
// devices view to connect; with --offline, or when a simulated set-up cannot start, the offline model.
std::unique_ptr<aramis::gui::SetupModel> makeModel(const aramis::SetUp& setup, const aramis::gui::GuiOptions& options,
                                                   const std::vector<aramis::gui::ConsolePlacement>& console) {
  if (!options.offline) {
    const bool simulated = aramis::gui::RoomSetupModel::allSimulated(setup);
    try {
      return std::make_unique<aramis::gui::RoomSetupModel>(setup, console, simulated || options.connect);
    } catch (const std::exception& e) {
      if (!simulated) {
        std::cerr << "aramis: " << e.what() << "; connect the devices in the devices view\n";
        return std::make_unique<aramis::gui::RoomSetupModel>(setup, console, false);
      }
      std::cerr << "aramis: the simulated set-up did not start (" << e.what() << "); showing it offline\n";
    }
  }
  return std::make_unique<aramis::gui::OfflineSetupModel>(setup, console);
}

int runGui(int argc, char** argv, const aramis::SetUp& setup, const aramis::gui::GuiOptions& options,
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
    QTimer::singleShot(0, &window, [&] {
      const double ready_s = std::chrono::duration<double>(Clock::now() - started).count();
      std::fprintf(stderr, "aramis: ready in %.2f s (%s)\n", ready_s, window.model().status().c_str());
    });
    if (const auto quit_s = options.quitTime()) {
      QTimer::singleShot(static_cast<int>(*quit_s * 1000.0), &window, [&] {
        if (options.screenshot) {
          window.updateGUI();
          const QImage picture = window.screenshot();
          if (picture.isNull() || !picture.save(QString::fromStdString(options.screenshot->string()), "PNG")) {
            std::cerr << "aramis: could not write the screenshot " << *options.screenshot << "\n";
            exit_code = kExitScreenshotFailed;
          }
        }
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
  aramis::SetUp setup;
  std::vector<aramis::gui::ConsolePlacement> console;
  std::unique_ptr<aramis::storage::Store> store;
  try {
    setup = aramis::SetUp::loadNamed(options.setup);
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
