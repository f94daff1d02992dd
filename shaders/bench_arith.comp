#version 450
// Arithmetic peaks for bench/ceiling_bench.cpp: each invocation reads one vec4, runs kSteps
// dependent steps of one operation on two independent vec4 chains (8 operations a step), and
// writes their sum, so that memory is a small share of the time. Specialization: constant 0 =
// workgroup size; constant 1 = the operation (kOp* in shaders/bench_copy.h); constant 2 = steps.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "bench_copy.h"
#include "copy.h"

layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint kOp = kOpFma;
layout(constant_id = 2) const uint kSteps = 64;

layout(set = 0, binding = 0, std430) readonly buffer Src {
  vec4 src[];
};
layout(set = 0, binding = 1, std430) writeonly buffer Dst {
  vec4 dst[];
};
layout(push_constant) uniform Push {
  CopyPush p;  // count: vec4 items
};

// One step; every operation keeps x in a bounded range, so no chain overflows or flushes.
vec4 apply(vec4 x) {
  if (kOp == kOpFma) return fma(x, vec4(0.999), vec4(0.001));
  if (kOp == kOpPow) return pow(x, vec4(0.999));  // x > 0: Quick's pow(ratio, n - 1)
  if (kOp == kOpSin) return sin(x);               // Free's sine
  return exp2(-x);
}

void main() {
  const uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  const uint i = group * gl_WorkGroupSize.x + gl_LocalInvocationID.x;
  if (i >= p.count) return;
  vec4 x = abs(src[i]) + 0.5;
  vec4 y = x.wzyx + 0.25;
  [[unroll]] for (uint s = 0; s < kSteps; ++s) {
    x = apply(x);
    y = apply(y);
  }
  dst[i] = x + y;
}
