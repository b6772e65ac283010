#version 450 core
// GLSL prelude of the virtual-obstacle pass (see vobs_kernel.glsl): the host-language macros and the
// problem buffer. The back end concatenates vobs_prelude.frag, vobs_kernel.glsl and vobs_main.frag.
#define P precise
#define INOUT(T) inout T
layout(std430, binding = 0) readonly buffer VobsData {
  float vo_data[];
};
#define DATA(k) vo_data[k]
