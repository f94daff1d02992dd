#version 450
// Step F, Free: a sine movement proportional to the local peak on brows, corner lips, cheeks.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

float regionPhase(uint region) {
  return region == kRegionBrows ? model.phaseBrows
       : region == kRegionCornerLips ? model.phaseCornerLips : model.phaseCheeks;
}

// nu * f / fps + phase in cycles, reduced to [-0.5, 0.5): the whole-frame parts f_j * cyclesHi[j]
// are exact (layout header), so only the small cyclesLo terms and two sums round.
float sineCycles(JobDesc d, uint f, float phase) {
  float f0 = float(f & 1023u), f1 = float((f >> 10u) & 1023u), f2 = float(f >> 20u);
  float hi = fract(fract(f0 * d.cyclesHi[0]) + fract(f1 * d.cyclesHi[1]));
  hi = fract(hi + fract(f2 * d.cyclesHi[2]));  // exact: multiples of 2^-12 below 2
  float lo = (f0 * d.cyclesLo[0] + f1 * d.cyclesLo[1]) + f2 * d.cyclesLo[2];
  float c = fract(fract(hi + phase) + lo);
  return c >= 0.5 ? c - 1.0 : c;
}

void main() {
  Lane l;
  if (!invocation(l)) return;
  JobDesc d = jobs[l.job];
  uint region = model.region[l.ch];
  if (d.flow >= 0.0 || region == kRegionNone) return;
  float strength = -d.flow * model.freeAmplitude;
  float epsI = intensityThreshold(d, stats[d.statsBase + l.local].peak);
  float phase = regionPhase(region);
  uint begin, end;
  frameWindow(d, begin, end);
  for (uint f = begin; f < end; ++f) {
    uint at = outIndex(d, l.local, f);
    float e = envelope[at];
    outputs[at] += strength * e * gate(e, epsI) * sin(kTwoPi * sineCycles(d, f, phase));
  }
}
