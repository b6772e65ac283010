// Checks a screenshot of the GUI (formats.md 6):
//   aramis_screenshot_check FILE.png WIDTH HEIGHT
// The picture must have the main window's size, must not be uniform (many
// colours, not mostly black), and the 3D scene must be in it: enough pixels of
// the robots' orange (RobotViewStyle) shaded by the lights.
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

int fail(const std::string& message) {
  std::fprintf(stderr, "screenshot check: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) return fail("usage: aramis_screenshot_check FILE.png WIDTH HEIGHT");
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
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QRgb rgb = image.pixel(x, y);
      colours.insert(rgb & 0xffffffu);
      const QColor c(rgb);
      if (c.value() < 10) ++dark;
      if (isRobotOrange(c)) ++orange;
    }
  }
  const long pixels = static_cast<long>(image.width()) * image.height();
  std::printf("screenshot check: %dx%d, %zu colours, %.1f %% black, %ld robot-orange pixels\n", image.width(),
              image.height(), colours.size(), 100.0 * static_cast<double>(dark) / static_cast<double>(pixels), orange);
  if (colours.size() < 64) return fail("picture is (nearly) uniform: " + std::to_string(colours.size()) + " colours");
  if (dark * 2 > pixels) return fail("picture is mostly black: the 3D scene was not rendered");
  if (orange < 2000) return fail("too few robot-coloured pixels (" + std::to_string(orange) + "): robots not drawn");
  return 0;
}
