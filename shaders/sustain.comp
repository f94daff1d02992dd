#version 450
// Step T, Sustained: the window-4 box filter applied rho = e * K times, the last pass fractional.
// Dispatch `step` runs box pass `step` of every part that has one, from one buffer into the
// other (output -> envelope on even passes, back on odd ones; the envelope is free after Quick),
// so a pass's frame windows are independent. A part whose pass count T is odd has its result in
// the envelope after pass T - 1 and copies it back at step T.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

float source(bool fromEnvelope, uint at) { return fromEnvelope ? envelope[at] : outputs[at]; }

// Pass `p` over the window; taps f-2..f+1 on even passes, f-1..f+2 on odd ones, edges clamped.
// The result is (1 - weight) * old + weight * filtered (weight 1 for a whole pass).
void boxPass(JobDesc d, uint local, uint p, float weight, uint begin, uint end) {
  bool odd = (p & 1u) == 1u;  // odd passes read the envelope and write the output
  int last = int(d.frames) - 1;
  int first = odd ? -1 : -2;
  for (uint f = begin; f < end; ++f) {
    int g = int(f) + first;
    float t0 = source(odd, outIndex(d, local, uint(clamp(g, 0, last))));
    float t1 = source(odd, outIndex(d, local, uint(clamp(g + 1, 0, last))));
    float t2 = source(odd, outIndex(d, local, uint(clamp(g + 2, 0, last))));
    float t3 = source(odd, outIndex(d, local, uint(clamp(g + 3, 0, last))));
    float filtered = 0.25 * (((t0 + t1) + t2) + t3);
    uint at = outIndex(d, local, f);
    float old = source(odd, at);
    float y = weight == 1.0 ? filtered : (1.0 - weight) * old + weight * filtered;
    if (odd) {
      outputs[at] = y;
    } else {
      envelope[at] = y;
    }
  }
}

void main() {
  Lane l;
  if (!invocation(l)) return;
  JobDesc d = jobs[l.job];
  if (d.time >= 0.0) return;
  uint begin, end;
  frameWindow(d, begin, end);
  uint whole = uint(floor(d.repeats));
  float fraction = d.repeats - float(whole);
  uint passes = whole + (fraction > 0.0 ? 1u : 0u);
  uint p = pass.step;
  if (p < passes) {
    boxPass(d, l.local, p, p < whole ? 1.0 : fraction, begin, end);
  } else if (p == passes && (passes & 1u) == 1u) {
    for (uint f = begin; f < end; ++f) outputs[outIndex(d, l.local, f)] = envelope[outIndex(d, l.local, f)];
  }
}
