#version 450 core
// GLSL prelude of the virtual-obstacle pass (see vobs_kernel.glsl): the host-language macros and the
// problem buffer. The back end concatenates vobs_prelude.frag, vobs_kernel.glsl and vobs_main.frag.
// The buffer is a uniform block (the same for every fragment: llvmpipe loads it once per SIMD group
// instead of gathering per fragment as from an SSBO), 4096 vec4 = 64 KiB, GL_MAX_UNIFORM_BLOCK_SIZE.
#define P precise
#define INOUT(T) inout T
layout(std140, binding = 0) uniform VobsData {
  vec4 vo_data[4096];
};
#define DATA(k) vo_data[(k) >> 2][(k) & 3]
// The same memory as a buffer texture of RGBA32F texels (OsmesaVobs binds both): llvmpipe reads a uniform-block
// element at a constant offset once per SIMD group, but at an offset from a loop variable or from the buffer
// one float per fragment at a time; a texel fetch loads a fragment's four floats at once.
layout(binding = 0) uniform samplerBuffer vo_tex;
#define FETCH4(k) texelFetch(vo_tex, (k) >> 2)
// No early return in the separating-axis test: the fragments of a SIMD group run every axis anyway.
#define VO_SEPARATES(c) \
  if (c) apart = true;
