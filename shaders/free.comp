#version 450
// Step F, Free: a sine movement proportional to the local peak on brows, corner lips, cheeks.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

void main() {
  Lane l;
  JobDesc d;
  if (!invocation(l, d)) return;
  if (!routed(d, kRouteFree) || !freeChannel(d, l.ch)) return;
  float strength = -d.flow * model.freeAmplitude;
  float epsI = intensityThreshold(d, stats[d.statsBase + l.local].peak);
  float phase = regionPhase(model.region[l.ch]);
  uint begin, end;
  frameWindow(d, begin, end);
  for (uint f = begin; f < end; ++f) {
    uint at = outIndex(d, l.local, f);
    float e = envelope[at];
    outputs[at] = freeMoved(outputs[at], strength, e, gate(e, epsI), freeSine(d, f, phase));
  }
}
