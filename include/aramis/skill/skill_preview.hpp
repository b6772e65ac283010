#pragma once
// An off-screen preview picture of an instantiated skill (aramis-cli skill apply --preview): a software
// rasterizer looking along the task frame's z axis (orthographic): the tip path of every track in its colour,
// the obstacle cells of the fluid grids in grey, the scene obstacles in red outline and the ports (clamped to
// the border when outside the view) as squares. PNG (8-bit RGB) with uncompressed deflate blocks, so no
// compression library is needed.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "aramis/model/scene.hpp"
#include "aramis/skill/instantiation.hpp"

namespace aramis::skill {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, 3 bytes per pixel
};

RgbImage renderSkillPreview(const SkillResult& result, const model::Scene& scene, int width = 800, int height = 600);
// The PNG bytes of an image (signature, IHDR, IDAT of stored deflate blocks, IEND).
std::vector<std::uint8_t> encodePng(const RgbImage& image);
// Renders and writes atomically; throws std::runtime_error on an I/O failure.
void writeSkillPreview(const std::filesystem::path& file, const SkillResult& result, const model::Scene& scene);

}  // namespace aramis::skill
