#pragma once
// Internal: the C++ instance of shaders/vobs_kernel.glsl (vobs_cpu_kernel.cpp, compiled with
// -ffp-contract=off so that no multiply-add is fused: the same binary32 operations as the shader).
#include <array>

namespace aramis::fluid::detail {

struct KernelArm {
  bool ok = false;
  std::array<float, 6> q{};
};

// vobsSample(a, b) of the kernel on `data`.
int kernelSample(const float* data, int a, int b);
// solveArm() of the kernel for a tip at v on the given branch.
KernelArm kernelSolveArm(const float* data, const std::array<float, 3>& v, int shoulder, int elbow, int flip);

}  // namespace aramis::fluid::detail
