#version 450
// Step F, Free: a sine movement proportional to the local peak on brows, corner lips, cheeks.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

float regionPhase(uint region) {
  return region == kRegionBrows ? model.phaseBrows
       : region == kRegionCornerLips ? model.phaseCornerLips : model.phaseCheeks;
}

void main() {
  uint job, ch;
  if (!invocation(job, ch)) return;
  JobDesc d = jobs[job];
  uint region = model.region[ch];
  if (d.flow >= 0.0 || region == kRegionNone) return;
  float strength = -d.flow * model.freeAmplitude;
  float epsI = intensityThreshold(d, stats[d.statsBase + ch].peak);
  float phase0 = regionPhase(region);
  for (uint f = 0u; f < d.frames; ++f) {
    float cycles =
        fract(fract(float(f >> 10u) * d.cyclesPerBlock) + float(f & 1023u) * d.cyclesPerFrame);
    uint at = outIndex(d, ch, f);
    float e = envelope[at];
    outputs[at] += strength * e * gate(e, epsI) * sin(kTwoPi * cycles + phase0);
  }
}
