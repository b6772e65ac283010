// The C++ instance of the virtual-obstacle kernel: shaders/vobs_kernel.glsl compiled as C++ inside a struct,
// with a prelude that gives it GLSL's vec3 and the problem buffer. This file is compiled with
// -ffp-contract=off (src/fluid/sources.cmake).
#include "vobs_cpu_kernel.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

namespace aramis::fluid::detail {

namespace {

struct vec3 {  // NOLINT(readability-identifier-naming): GLSL's name
  float x = 0.0f, y = 0.0f, z = 0.0f;
  vec3() = default;
  vec3(float a, float b, float c) : x(a), y(b), z(c) {}
};

struct Kernel {
  using uint = std::uint32_t;  // NOLINT(readability-identifier-naming): GLSL's name
  const float* data_;
  static float sqrt(float v) { return std::sqrt(v); }
  static float floor(float v) { return std::floor(v); }
  static int findLSB(uint v) { return std::countr_zero(v); }  // v != 0 (GLSL gives -1 for 0)

#define P
#define INOUT(T) T&
#define DATA(k) data_[k]
#define VO_EXIT_IF(hit) \
  if (hit) return true;
#define VO_SEPARATES(c) \
  if (c) return false;
#include "../../shaders/vobs_kernel.glsl"
#undef P
#undef INOUT
#undef DATA
#undef VO_EXIT_IF
#undef VO_SEPARATES
};

}  // namespace

int kernelSample(const float* data, int a, int b) { return Kernel{data}.vobsSample(a, b); }

KernelArm kernelSolveArm(const float* data, const std::array<float, 3>& v, int shoulder, int elbow, int flip) {
  Kernel k{data};
  Kernel::ArmState st;
  KernelArm out;
  out.ok = k.solveArm(vec3(v[0], v[1], v[2]), shoulder, elbow, flip, st);
  for (int j = 0; j < 6; ++j) out.q[static_cast<std::size_t>(j)] = st.q[j];
  return out;
}

}  // namespace aramis::fluid::detail
