#version 450
// Step A: the envelope E (local peak within the time threshold), for jobs that use it.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

void main() {
  uint job, ch;
  if (!invocation(job, ch)) return;
  JobDesc d = jobs[job];
  bool quick = d.time > 0.0;
  bool free = d.flow < 0.0 && model.region[ch] != kRegionNone;
  if (!quick && !free) return;
  float r = (1.0 - model.kBeta * d.time) * model.tau0 * d.fps;
  int r0 = int(floor(r));
  float phi = r - float(r0);
  int last = int(d.frames) - 1;
  for (int f = 0; f <= last; ++f) {
    float inner = 0.0;  // max over |g - f| <= r0
    for (int g = max(f - r0, 0); g <= min(f + r0, last); ++g) {
      inner = max(inner, abs(outputs[outIndex(d, ch, uint(g))]));
    }
    float outer = inner;  // max over |g - f| <= r0 + 1
    if (f - r0 - 1 >= 0) outer = max(outer, abs(outputs[outIndex(d, ch, uint(f - r0 - 1))]));
    if (f + r0 + 1 <= last) outer = max(outer, abs(outputs[outIndex(d, ch, uint(f + r0 + 1))]));
    envelope[outIndex(d, ch, uint(f))] = (1.0 - phi) * inner + phi * outer;
  }
}
