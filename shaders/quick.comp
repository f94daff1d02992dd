#version 450
// Step T, Quick (eq. 3): y * min(|y| / E, 1)^(n - 1); local peaks keep their value exactly.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

void main() {
  Lane l;
  JobDesc d;
  if (!invocation(l, d)) return;
  if (!routed(d, kRouteQuick)) return;
  float epsI = intensityThreshold(d, stats[d.statsBase + l.local].peak);
  float gain = d.time * (model.nMax - 1.0);
  uint begin, end;
  frameWindow(d, begin, end);
  for (uint f = begin; f < end; ++f) {
    uint at = outIndex(d, l.local, f);
    float e = envelope[at];
    outputs[at] = quickened(outputs[at], e, gain * gate(e, epsI));
  }
}
