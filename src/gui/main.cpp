// aramis: the Qt/Coin3D GUI of the ARAMIS four-arm surgical robot, here with the
// simulated default set-up (formats.md 6 for the command line).
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <Inventor/Qt/SoQt.h>
#include <QApplication>
#include <QTimer>

#include "aramis/model/setup.hpp"
#include "command_line.hpp"
#include "main_window.hpp"

namespace {

constexpr int kExitScreenshotFailed = 1;
constexpr int kExitUsage = 2;

int runGui(int argc, char** argv, const aramis::SetUp& setup, const aramis::gui::GuiOptions& options) {
  SoQt::init(argc, argv, "aramis", "Aramis");
  int exit_code = 0;
  {
    aramis::gui::MainWindow window(setup);
    window.show();
    if (const auto quit_s = options.quitTime()) {
      QTimer::singleShot(static_cast<int>(*quit_s * 1000.0), &window, [&] {
        if (options.screenshot) {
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
  try {
    setup = aramis::SetUp::loadNamed(options.setup);
  } catch (const std::exception& e) {
    std::cerr << "aramis: cannot load set-up '" << options.setup << "': " << e.what() << "\n";
    return kExitUsage;
  }
  return runGui(argc, argv, setup, options);
}
