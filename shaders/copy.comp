#version 450
// Streaming copy, one 16-byte uvec4 per item: the device's memory-bandwidth ceiling.
// Specialization: constant 0 = workgroup size; constant 1 = items per invocation (unrolled).
// Workgroup w copies items [w * local * K, (w + 1) * local * K), invocation i the items
// w * local * K + j * local + i for j < K, so neighbouring invocations touch neighbouring
// addresses at every step (coalesced on GPUs, contiguous vector lanes on lavapipe).
#extension GL_GOOGLE_include_directive : require
#include "copy.h"

layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint kItemsPerInvocation = 1;

layout(set = 0, binding = 0, std430) readonly buffer Src {
  uvec4 src[];
};
layout(set = 0, binding = 1, std430) writeonly buffer Dst {
  uvec4 dst[];
};
layout(push_constant) uniform Push {
  CopyPush p;
};

void main() {
  // 2-D grids lift the maxComputeWorkGroupCount[0] limit: groups are numbered row by row.
  const uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  const uint local = gl_WorkGroupSize.x;
  const uint base = group * local * kItemsPerInvocation + gl_LocalInvocationID.x;
  for (uint j = 0; j < kItemsPerInvocation; ++j) {
    const uint i = base + j * local;
    if (i < p.count) {
      dst[p.dstOffset + i] = src[p.srcOffset + i];
    }
  }
}
