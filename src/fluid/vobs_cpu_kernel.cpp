// The C++ instance of the virtual-obstacle kernel, one sample at a time (vobs_glsl_kernel.hpp: the shader
// compiled as C++). This file is compiled with -ffp-contract=off (src/fluid/sources.cmake).
#include "vobs_cpu_kernel.hpp"

#include "vobs_glsl_kernel.hpp"

namespace aramis::fluid::detail {

using glsl::Kernel;
using glsl::vec3;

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
