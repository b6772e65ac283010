// Software preview of an instantiated skill and a minimal PNG encoder (skill_preview.hpp).
#include "aramis/skill/skill_preview.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "aramis/io/csv.hpp"
#include "aramis/kinematics/frame.hpp"

namespace aramis::skill {

namespace {

using Rgb = std::array<std::uint8_t, 3>;

// Orthographic view onto the task frame's x-y plane, fitted to the tip paths with a border.
class View {
 public:
  View(const SkillResult& r, int w, int h) : w_(w), h_(h), task_T_basis_(r.basis_T_task.inverse()) {
    Eigen::Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
    for (const auto& [id, samples] : r.recording.tracks)
      for (const io::TrajectorySample& s : samples) {
        const Eigen::Vector2d p = plane(s.position);
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    if (lo.x() > hi.x()) lo = hi = Eigen::Vector2d::Zero();
    centre_ = 0.5 * (lo + hi);
    const Eigen::Vector2d span = (hi - lo).cwiseMax(Eigen::Vector2d(10.0, 10.0)) * 1.15;
    scale_ = std::min(w / span.x(), h / span.y());
  }
  Eigen::Vector2d plane(const Eigen::Vector3d& basis) const { return (task_T_basis_ * basis).head<2>(); }
  Eigen::Vector2d pixel(const Eigen::Vector3d& basis) const {
    const Eigen::Vector2d p = plane(basis) - centre_;
    return {0.5 * w_ + scale_ * p.x(), 0.5 * h_ - scale_ * p.y()};
  }
  double scale() const { return scale_; }

 private:
  int w_, h_;
  Eigen::Isometry3d task_T_basis_;
  Eigen::Vector2d centre_;
  double scale_ = 1.0;
};

class Canvas {
 public:
  explicit Canvas(RgbImage& img) : img_(img) {}
  void dot(int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= img_.width || y >= img_.height) return;
    const auto i =
        3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(img_.width) + static_cast<std::size_t>(x));
    for (std::size_t k = 0; k < 3; ++k) img_.rgb[i + k] = c[k];
  }
  void disc(const Eigen::Vector2d& p, double r, const Rgb& c) {
    for (int y = static_cast<int>(p.y() - r); y <= static_cast<int>(p.y() + r); ++y)
      for (int x = static_cast<int>(p.x() - r); x <= static_cast<int>(p.x() + r); ++x)
        if (std::hypot(x - p.x(), y - p.y()) <= r) dot(x, y, c);
  }
  void line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Rgb& c, double width = 1.0) {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm())));
    for (int i = 0; i <= n; ++i) disc(a + (b - a) * (static_cast<double>(i) / n), 0.5 * width, c);
  }

 private:
  RgbImage& img_;
};

const Rgb kTrackColours[] = {{200, 30, 30}, {30, 90, 220}, {20, 150, 60}, {150, 80, 170}};

void drawFluidCells(Canvas& cv, const View& v, const SkillResult& r) {
  for (const FluidInstance& f : r.fluids)
    for (int iy = 0; iy < f.flags.height(); ++iy)
      for (int ix = 0; ix < f.flags.width(); ++ix)
        if (f.flags.obstacle(ix, iy))
          cv.disc(v.pixel(f.plane.toBasis({ix + 0.5, iy + 0.5})), 0.5 * f.plane.cellSize() * v.scale(),
                  {205, 205, 205});
}

void drawObstacles(Canvas& cv, const View& v, const model::Scene& scene) {
  for (const model::SceneObstacle& o : scene.obstacles) {
    const double r = o.type == model::SceneObstacle::Type::Sphere ? o.radius_mm : o.half_mm.norm();
    const Eigen::Vector2d c = v.pixel(o.center_mm);
    const double rp = r * v.scale();
    for (int k = 0; k < 360; ++k) {
      const double a = kinematics::deg2rad(k);
      cv.disc(c + rp * Eigen::Vector2d(std::cos(a), std::sin(a)), 1.0, {230, 60, 60});
    }
  }
}

void drawPorts(Canvas& cv, const View& v, const model::Scene& scene, int w, int h) {
  for (const model::Track& t : scene.setup.tracks) {
    Eigen::Vector2d p = v.pixel(t.port_mm);
    p = p.cwiseMax(Eigen::Vector2d(4, 4)).cwiseMin(Eigen::Vector2d(w - 5, h - 5));
    const Rgb c = kTrackColours[(t.id - 1) % 4];
    for (int dy = -4; dy <= 4; ++dy)
      for (int dx = -4; dx <= 4; ++dx)
        if (std::max(std::abs(dx), std::abs(dy)) >= 3)
          cv.dot(static_cast<int>(p.x()) + dx, static_cast<int>(p.y()) + dy, c);
  }
}

void drawPaths(Canvas& cv, const View& v, const SkillResult& r) {
  for (const auto& [id, samples] : r.recording.tracks) {
    const Rgb c = kTrackColours[(id - 1) % 4];
    for (std::size_t i = 1; i < samples.size(); ++i)
      cv.line(v.pixel(samples[i - 1].position), v.pixel(samples[i].position), c, 2.0);
    if (!samples.empty()) cv.disc(v.pixel(samples.front().position), 5.0, c);
  }
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc = 0xFFFFFFFFu) {
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc;
}

void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<std::uint8_t>(v >> s));
}

void chunk(std::vector<std::uint8_t>& out, const char* type, const std::vector<std::uint8_t>& data) {
  put32(out, static_cast<std::uint32_t>(data.size()));
  std::vector<std::uint8_t> body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  out.insert(out.end(), body.begin(), body.end());
  put32(out, crc32(body.data(), body.size()) ^ 0xFFFFFFFFu);
}

// zlib stream of stored (uncompressed) deflate blocks.
std::vector<std::uint8_t> zlibStored(const std::vector<std::uint8_t>& raw) {
  std::vector<std::uint8_t> z = {0x78, 0x01};
  std::size_t pos = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - pos);
    z.push_back(pos + n == raw.size() ? 1 : 0);
    z.push_back(static_cast<std::uint8_t>(n & 0xFF));
    z.push_back(static_cast<std::uint8_t>(n >> 8));
    z.push_back(static_cast<std::uint8_t>(~n & 0xFF));
    z.push_back(static_cast<std::uint8_t>((~n >> 8) & 0xFF));
    z.insert(z.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos),
             raw.begin() + static_cast<std::ptrdiff_t>(pos + n));
    pos += n;
  } while (pos < raw.size());
  std::uint32_t a = 1, b = 0;
  for (const std::uint8_t c : raw) {
    a = (a + c) % 65521u;
    b = (b + a) % 65521u;
  }
  put32(z, (b << 16) | a);
  return z;
}

}  // namespace

RgbImage renderSkillPreview(const SkillResult& result, const model::Scene& scene, int width, int height) {
  RgbImage img{width, height, std::vector<std::uint8_t>(3 * static_cast<std::size_t>(width * height), 255)};
  const View view(result, width, height);
  Canvas cv(img);
  drawFluidCells(cv, view, result);
  drawObstacles(cv, view, scene);
  drawPaths(cv, view, result);
  drawPorts(cv, view, scene, width, height);
  return img;
}

std::vector<std::uint8_t> encodePng(const RgbImage& img) {
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> ihdr;
  put32(ihdr, static_cast<std::uint32_t>(img.width));
  put32(ihdr, static_cast<std::uint32_t>(img.height));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8 bit, RGB, deflate, adaptive filters, no interlace
  chunk(out, "IHDR", ihdr);
  std::vector<std::uint8_t> raw;
  const auto row = 3 * static_cast<std::size_t>(img.width);
  for (std::size_t y = 0; y < static_cast<std::size_t>(img.height); ++y) {
    raw.push_back(0);  // filter: none
    raw.insert(raw.end(), img.rgb.begin() + static_cast<std::ptrdiff_t>(y * row),
               img.rgb.begin() + static_cast<std::ptrdiff_t>((y + 1) * row));
  }
  chunk(out, "IDAT", zlibStored(raw));
  chunk(out, "IEND", {});
  return out;
}

void writeSkillPreview(const std::filesystem::path& file, const SkillResult& result, const model::Scene& scene) {
  const std::vector<std::uint8_t> png = encodePng(renderSkillPreview(result, scene));
  io::AtomicFile out(file);
  if (std::fwrite(png.data(), 1, png.size(), out.handle()) != png.size())
    throw std::runtime_error(file.string() + ": write failed");
  out.commit();
}

}  // namespace aramis::skill
