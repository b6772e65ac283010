// Checks a screenshot of the GUI (docs/gui.md):
//   aramis_screenshot_check FILE.png WIDTH HEIGHT [overview|endoscope]
// The picture must have the given size, must not be uniform (many colours, not
// mostly black), and the 3D scene must be in it. overview (the main window): enough
// pixels of the robots' orange (RobotViewStyle) shaded by the lights. endoscope (the
// endoscope's view from inside the patient, where no robot is seen): enough pixels of
// the instruments' light grey steel shafts (InstrumentViewStyle).
#include <QColor>
#include <QImage>
#include <cstdio>
#include <set>
#include <string>

namespace {

bool isRobotOrange(const QColor& c) {
  // Hue of (0.91, 0.54, 0.17) is about 30 deg; shading keeps hue and saturation.
  return c.hue() >= 15 && c.hue() <= 45 && c.saturation() >= 150 && c.value() >= 80;
}

bool isSteel(const QColor& c) { return c.saturation() < 40 && c.value() >= 110; }

int fail(const std::string& message) {
  std::fprintf(stderr, "screenshot check: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) return fail("usage: aramis_screenshot_check FILE.png WIDTH HEIGHT [overview|endoscope]");
  const bool endoscope = argc == 5 && std::string(argv[4]) == "endoscope";
  const QImage image(QString::fromLocal8Bit(argv[1]));
  if (image.isNull()) return fail(std::string("cannot read ") + argv[1]);
  const int width = std::stoi(argv[2]);
  const int height = std::stoi(argv[3]);
  if (image.width() != width || image.height() != height) {
    return fail("size " + std::to_string(image.width()) + "x" + std::to_string(image.height()) + ", expected " +
                std::to_string(width) + "x" + std::to_string(height));
  }
  std::set<QRgb> colours;
  long dark = 0;
  long orange = 0;
  long steel = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QRgb rgb = image.pixel(x, y);
      colours.insert(rgb & 0xffffffu);
      const QColor c(rgb);
      if (c.value() < 10) ++dark;
      if (isRobotOrange(c)) ++orange;
      if (isSteel(c)) ++steel;
    }
  }
  const long pixels = static_cast<long>(image.width()) * image.height();
  std::printf("screenshot check: %dx%d, %zu colours, %.1f %% black, %ld robot-orange pixels, %ld steel pixels\n",
              image.width(), image.height(), colours.size(),
              100.0 * static_cast<double>(dark) / static_cast<double>(pixels), orange, steel);
  if (colours.size() < 64) return fail("picture is (nearly) uniform: " + std::to_string(colours.size()) + " colours");
  if (dark * 2 > pixels) return fail("picture is mostly black: the 3D scene was not rendered");
  if (endoscope) {
    if (steel < 1000) return fail("too few steel pixels (" + std::to_string(steel) + "): instruments not in view");
    return 0;
  }
  if (orange < 2000) return fail("too few robot-coloured pixels (" + std::to_string(orange) + "): robots not drawn");
  return 0;
}
