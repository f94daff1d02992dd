#version 450
// Step F, Free: a sine movement proportional to the local peak on brows, corner lips, cheeks.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

void main() {
  Lane l;
  JobDesc d;
  if (!invocation(l, d)) return;
  uint region = model.region[l.ch];
  if (d.fused != 0u || d.flow >= 0.0 || region == kRegionNone) return;
  float strength = -d.flow * model.freeAmplitude;
  float epsI = intensityThreshold(d, stats[d.statsBase + l.local].peak);
  float phase = regionPhase(region);
  uint begin, end;
  frameWindow(d, begin, end);
  for (uint f = begin; f < end; ++f) {
    uint at = outIndex(d, l.local, f);
    outputs[at] += freeMovement(d, f, envelope[at], epsI, strength, phase);
  }
}
