#pragma once
// Internal: the C++ instances of shaders/vobs_kernel.glsl (vobs_cpu_kernel.cpp: the shader compiled as C++,
// one sample at a time; vobs_cpu_lanes.cpp: the same operations on four samples at once in SSE lanes), both
// compiled with -ffp-contract=off so that no multiply-add is fused: the same binary32 operations as the shader.
#include <array>
#include <cstdint>
#include <vector>

namespace aramis::fluid::detail {

struct KernelArm {
  bool ok = false;
  std::array<float, 6> q{};
};

// vobsSample(a, b) of the kernel on `data`.
int kernelSample(const float* data, int a, int b);
// solveArm() of the kernel for a tip at v on the given branch.
KernelArm kernelSolveArm(const float* data, const std::array<float, 3>& v, int shoulder, int elbow, int flip);

constexpr int kKernelLanes = 4;
// Each float of the problem buffer kKernelLanes times (the lane form's broadcast operands).
std::vector<float> kernelLaneSplats(const std::vector<float>& data);
// row[a] = vobsSample(a, b) for a in [0, n), four samples at a time (what the CPU back end runs);
// splats = kernelLaneSplats of the buffer.
void kernelRow(const float* data, const float* splats, int b, int n, std::uint8_t* row);
// solveArm() of the lane form for four tips on the problem's branch (tests: the same joints as kernelSolveArm).
std::array<KernelArm, kKernelLanes> kernelSolveArmLanes(const std::vector<float>& data,
                                                        const std::array<std::array<float, 3>, kKernelLanes>& v);

}  // namespace aramis::fluid::detail
