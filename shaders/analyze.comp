#version 450
// Step A: the envelope E (local peak within the time threshold), for jobs that use it.
// The inner window's max slides: each frame reads the one frame entering the window, and the
// whole window again only when the frame holding the max has left it (the max is exact either
// way, so the result does not depend on where a dispatch's frame window starts).
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

float magnitude(JobDesc d, uint local, int g) {
  return abs(outputs[outIndex(d, local, uint(g))]);
}

// The max of |y| over [lo, hi] into m, and the last frame holding it into at.
void windowMax(JobDesc d, uint local, int lo, int hi, out float m, out int at) {
  m = 0.0;
  at = lo;
  for (int g = lo; g <= hi; ++g) {
    float v = magnitude(d, local, g);
    if (v >= m) {
      m = v;
      at = g;
    }
  }
}

void main() {
  Lane l;
  JobDesc d;
  if (!invocation(l, d)) return;
  if (!routed(d, kRouteAnalyze) || !needsEnvelope(d, l.ch)) return;
  int r0 = int(floor(d.radius));
  float phi = d.radius - float(r0);
  int last = int(d.frames) - 1;
  uint begin, end;
  frameWindow(d, begin, end);
  if (begin >= end) return;
  float inner;  // max over |g - f| <= r0
  int at;       // the last frame in the window holding it
  windowMax(d, l.local, max(int(begin) - r0, 0), min(int(begin) + r0, last), inner, at);
  for (int f = int(begin); f < int(end); ++f) {
    if (f > int(begin)) {
      if (f + r0 <= last) {
        float v = magnitude(d, l.local, f + r0);
        if (v >= inner) {
          inner = v;
          at = f + r0;
        }
      }
      if (at < f - r0) windowMax(d, l.local, f - r0, min(f + r0, last), inner, at);
    }
    float outer = inner;  // max over |g - f| <= r0 + 1
    if (f - r0 - 1 >= 0) outer = max(outer, magnitude(d, l.local, f - r0 - 1));
    if (f + r0 + 1 <= last) outer = max(outer, magnitude(d, l.local, f + r0 + 1));
    envelope[outIndex(d, l.local, uint(f))] = envelopeOf(inner, outer, phi);
  }
}
