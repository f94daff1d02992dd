#version 450
// Step T, Quick (eq. 3): y * min(|y| / E, 1)^(n - 1); local peaks keep their value exactly.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

void main() {
  uint job, ch;
  if (!invocation(job, ch)) return;
  JobDesc d = jobs[job];
  if (d.time <= 0.0) return;
  float epsI = intensityThreshold(d, stats[d.statsBase + ch].peak);
  float gain = d.time * (model.nMax - 1.0);
  for (uint f = 0u; f < d.frames; ++f) {
    uint at = outIndex(d, ch, f);
    float e = envelope[at];
    float exponent = gain * gate(e, epsI);  // n - 1
    if (e <= 0.0 || exponent == 0.0) continue;
    float y = outputs[at];
    float ratio = min(abs(y) / e, 1.0);
    // pow(0, x) is undefined in GLSL for x <= 0 only; here x > 0, but keep 0 explicit.
    outputs[at] = ratio > 0.0 ? y * pow(ratio, exponent) : 0.0;
  }
}
