#pragma once
// The OSMesa back end of the virtual-obstacle map (thesis 5.7.5): a core-profile GL 4.5 context on Mesa's
// llvmpipe without a display, the kernel of shaders/vobs_kernel.glsl as a fragment shader over an n x n
// R8UI render target, the problem buffer as a uniform block, the samples read back. Same samples as
// computeSamplesCpu(), bit for bit. Lives in aramis_osmesa (links OSMesa) so that aramis_core stays free
// of GL.
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "aramis/fluid/virtual_obstacles.hpp"

namespace aramis::osmesa {

class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OsmesaVobs {
 public:
  // Creates the context and compiles the shaders found in shader_dir (default: <data>/shaders).
  // Throws GlError naming what failed (no context, a compile error with the driver's log).
  explicit OsmesaVobs(const std::filesystem::path& shader_dir = {});
  ~OsmesaVobs();
  OsmesaVobs(const OsmesaVobs&) = delete;
  OsmesaVobs& operator=(const OsmesaVobs&) = delete;

  fluid::SampleMap compute(const fluid::VirtualObstacleProblem& problem);
  std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aramis::osmesa
