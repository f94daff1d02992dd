#version 450
// Step A: the envelope E (local peak within the time threshold), for jobs that use it.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

void main() {
  Lane l;
  if (!invocation(l)) return;
  JobDesc d = jobs[l.job];
  bool quick = d.time > 0.0;
  bool free = d.flow < 0.0 && model.region[l.ch] != kRegionNone;
  if (!quick && !free) return;
  int r0 = int(floor(d.radius));
  float phi = d.radius - float(r0);
  int last = int(d.frames) - 1;
  uint begin, end;
  frameWindow(d, begin, end);
  for (int f = int(begin); f < int(end); ++f) {
    float inner = 0.0;  // max over |g - f| <= r0
    for (int g = max(f - r0, 0); g <= min(f + r0, last); ++g) {
      inner = max(inner, abs(outputs[outIndex(d, l.local, uint(g))]));
    }
    float outer = inner;  // max over |g - f| <= r0 + 1
    if (f - r0 - 1 >= 0) outer = max(outer, abs(outputs[outIndex(d, l.local, uint(f - r0 - 1))]));
    if (f + r0 + 1 <= last) outer = max(outer, abs(outputs[outIndex(d, l.local, uint(f + r0 + 1))]));
    envelope[outIndex(d, l.local, uint(f))] = (1.0 - phi) * inner + phi * outer;
  }
}
