#version 450
// Step T, Sustained: the window-4 box filter applied rho = e * K times, the last pass fractional.
// Each pass streams the channel in place, keeping the taps it has overwritten in registers.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

// One pass in place; taps f-2..f+1 on even passes, f-1..f+2 on odd ones, edges clamped. The
// result is blended as (1 - weight) * old + weight * filtered (weight 1 for a whole pass).
void boxPass(JobDesc d, uint ch, uint pass, float weight) {
  uint last = d.frames - 1u;
  bool even = (pass & 1u) == 0u;
  float first = outputs[outIndex(d, ch, 0u)];
  float back2 = first;  // old value at f - 2 (clamped)
  float back1 = first;  // old value at f - 1 (clamped)
  for (uint f = 0u; f <= last; ++f) {
    float here = outputs[outIndex(d, ch, f)];
    float ahead1 = outputs[outIndex(d, ch, min(f + 1u, last))];
    float sum;
    if (even) {
      sum = ((back2 + back1) + here) + ahead1;
    } else {
      float ahead2 = outputs[outIndex(d, ch, min(f + 2u, last))];
      sum = ((back1 + here) + ahead1) + ahead2;
    }
    float filtered = 0.25 * sum;
    outputs[outIndex(d, ch, f)] = weight == 1.0 ? filtered : (1.0 - weight) * here + weight * filtered;
    back2 = back1;
    back1 = here;
  }
}

void main() {
  uint job, ch;
  if (!invocation(job, ch)) return;
  JobDesc d = jobs[job];
  if (d.time >= 0.0) return;
  float scale = d.fps / 25.0;
  float rho = -d.time * model.k25 * scale * scale;
  uint whole = uint(floor(rho));
  float fraction = rho - float(whole);
  for (uint p = 0u; p < whole; ++p) boxPass(d, ch, p, 1.0);
  if (fraction > 0.0) boxPass(d, ch, whole, fraction);
}
