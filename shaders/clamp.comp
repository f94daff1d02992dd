#version 450
// Step C: clamp to the face model's movement range, widened to the input's own range.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

void main() {
  Lane l;
  JobDesc d;
  if (!invocation(l, d)) return;
  if (model.hasRange[l.ch] == 0u) return;
  ChannelStats s = stats[d.statsBase + l.local];
  float lo = min(model.rangeLo[l.ch], s.xmin);
  float hi = max(model.rangeHi[l.ch], s.xmax);
  uint begin, end;
  frameWindow(d, begin, end);
  for (uint f = begin; f < end; ++f) {
    uint at = outIndex(d, l.local, f);
    outputs[at] = clamp(outputs[at], lo, hi);
  }
}
