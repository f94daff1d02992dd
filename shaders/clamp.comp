#version 450
// Step C: clamp to the face model's movement range, widened to the input's own range.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

void main() {
  uint job, ch;
  if (!invocation(job, ch)) return;
  if (model.hasRange[ch] == 0u) return;
  JobDesc d = jobs[job];
  ChannelStats s = stats[d.statsBase + ch];
  float lo = min(model.rangeLo[ch], s.xmin);
  float hi = max(model.rangeHi[ch], s.xmax);
  for (uint f = 0u; f < d.frames; ++f) {
    uint at = outIndex(d, ch, f);
    outputs[at] = clamp(outputs[at], lo, hi);
  }
}
