#version 450
// Step M: y = a * x + b per channel, and the channel statistics later passes need (accumulated
// over the frame windows: the first window starts them).
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

void main() {
  Lane l;
  JobDesc d;
  if (!invocation(l, d)) return;
  if (!routed(d, kRouteModulate)) return;  // a fused part: fused.comp serves it
  uint begin, end;
  frameWindow(d, begin, end);
  if (begin >= end) return;
  float a, b;
  channelFunction(l.ch, d, a, b);
  // Member by member: glslang emits invalid SPIR-V for a ?: between a local and a buffer struct.
  float peak = 0.0;
  float xmin = inputs[inIndex(d, l.local, 0u)];
  float xmax = xmin;
  if (begin > 0u) {
    peak = stats[d.statsBase + l.local].peak;
    xmin = stats[d.statsBase + l.local].xmin;
    xmax = stats[d.statsBase + l.local].xmax;
  }
  for (uint f = begin; f < end; ++f) {
    float x = inputs[inIndex(d, l.local, f)];
    float y = a * x + b;
    outputs[outIndex(d, l.local, f)] = y;
    peak = max(peak, abs(y));
    xmin = min(xmin, x);
    xmax = max(xmax, x);
  }
  stats[d.statsBase + l.local] = ChannelStats(peak, xmin, xmax, 0.0);
}
