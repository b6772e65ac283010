#pragma once
// Internal: shaders/vobs_kernel.glsl compiled as C++ inside a struct, with a prelude that gives it GLSL's
// vec3 and the problem buffer. Included by vobs_cpu_kernel.cpp (one sample at a time) and vobs_cpu_lanes.cpp
// (its separating-axis test and box reads), both compiled with -ffp-contract=off (sources.cmake): the
// shader's binary32 operations, unfused, in the same order.
#include <bit>
#include <cmath>
#include <cstdint>

namespace aramis::fluid::detail::glsl {

struct vec3 {  // NOLINT(readability-identifier-naming): GLSL's name
  float x = 0.0f, y = 0.0f, z = 0.0f;
  vec3() = default;
  vec3(float a, float b, float c) : x(a), y(b), z(c) {}
};

struct vec4 {  // NOLINT(readability-identifier-naming): GLSL's name (only FETCH4 makes one)
  float x = 0.0f, y = 0.0f, z = 0.0f, w = 0.0f;
};

struct Kernel {
  using uint = std::uint32_t;  // NOLINT(readability-identifier-naming): GLSL's name
  const float* data_;
  explicit Kernel(const float* data) : data_(data) {}  // the kernel's own members (vo_cands) need no value
  static float sqrt(float v) { return std::sqrt(v); }
  static float floor(float v) { return std::floor(v); }
  static int findLSB(uint v) { return std::countr_zero(v); }  // v != 0 (GLSL gives -1 for 0)

#define P
#define INOUT(T) T&
#define DATA(k) data_[k]
#define FETCH4(k) \
  vec4 { data_[k], data_[(k) + 1], data_[(k) + 2], data_[(k) + 3] }
#define VO_SEPARATES(c) \
  if (c) return false;
#include "../../shaders/vobs_kernel.glsl"
#undef P
#undef INOUT
#undef DATA
#undef FETCH4
#undef VO_SEPARATES
};

}  // namespace aramis::fluid::detail::glsl
