#version 450
// Copy shapes for bench/ceiling_bench.cpp: the same bytes moved with different access shapes, to
// find what this device streams fastest. Specialization: constant 0 = workgroup size; constant 1
// = items per invocation (K, unrolled); constant 2 = the shape (shaders/bench_copy.h):
//   strided     uvec4 items; invocation i of group w copies w * local * K + j * local + i (j < K):
//               neighbouring lanes on neighbouring items at every step (copy.comp's shape)
//   contiguous  uvec4 items; invocation g copies its own run g * K .. g * K + K - 1
//   texel_*     the same two, reading through a uniform texel buffer (RGBA32UI), storage writes
//   scalar      one 4-byte uint per lane, strided
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "bench_copy.h"
#include "copy.h"

layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint kItems = 1;
layout(constant_id = 2) const uint kShape = kShapeStrided;

layout(set = 0, binding = 0, std430) readonly buffer Src {
  uvec4 src[];
};
layout(set = 0, binding = 0, std430) readonly buffer SrcWords {  // aliases Src
  uint srcWords[];
};
layout(set = 0, binding = 1, std430) writeonly buffer Dst {
  uvec4 dst[];
};
layout(set = 0, binding = 1, std430) writeonly buffer DstWords {  // aliases Dst
  uint dstWords[];
};
layout(set = 0, binding = 2) uniform usamplerBuffer srcTexels;  // Src as RGBA32UI texels
layout(push_constant) uniform Push {
  CopyPush p;  // count in the shape's items (uvec4, or uint for kShapeScalar)
};

bool contiguous() {
  return kShape == kShapeContiguous || kShape == kShapeTexelContiguous;
}

void copyItem(uint i) {
  if (i >= p.count) return;
  if (kShape == kShapeScalar) {
    dstWords[i] = srcWords[i];
  } else if (kShape == kShapeTexelStrided || kShape == kShapeTexelContiguous) {
    dst[i] = texelFetch(srcTexels, int(i));
  } else {
    dst[i] = src[i];
  }
}

void main() {
  const uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  const uint local = gl_WorkGroupSize.x;
  const uint lane = gl_LocalInvocationID.x;
  [[unroll]] for (uint j = 0; j < kItems; ++j) {
    copyItem(contiguous() ? (group * local + lane) * kItems + j
                          : group * local * kItems + j * local + lane);
  }
}
