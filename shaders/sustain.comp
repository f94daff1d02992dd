#version 450
// Step T, Sustained: the window-4 box filter applied rho = e * K times, the last pass fractional.
// Dispatch `step` runs box passes [step * F, step * F + F) (F = kSustainFuse) of every part that
// has them, as a cascade of F stages in registers: each stage keeps its last four inputs and hands
// each output straight to the next, so a channel is read once and written once per dispatch
// (frames past the window's end are read again as the last one).
// Dispatches go from one buffer into the other (output -> envelope on even steps, back on odd
// ones; the envelope is free after Quick), so a step's frame windows are independent. A part
// whose group count G is odd has its result in the envelope after step G - 1 and copies it back
// at step G.
//
// Edges: a stage treats the first and last frame it streams as the clip's edges (taps clamped,
// docs/algorithm.md). At the clip's own first and last frame that is the definition; inside a
// long clip the window reads kSustainHalo frames more on each side, and since each stage spoils
// at most 2 frames per side, the frames it writes are exactly the unwindowed result.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

float source(bool fromEnvelope, uint at) {
  return fromEnvelope ? envelope[at] : outputs[at];
}

void store(bool toOutput, uint at, float v) {
  if (toOutput) {
    outputs[at] = v;
  } else {
    envelope[at] = v;
  }
}

// Streams frames [s, e) through passes [first, first + stages) and writes frames [begin, end).
// Stage k holds taps w0..w3[k] and at step t takes its input frame i = t - D (D: the lags of the
// stages before it; a pass averages taps f-2..f+1 when even, lag 1, and f-1..f+2 when odd, lag 2)
// and outputs frame i - lag. Before its first frame s a stage idles; at s it fills its front
// taps with that frame (clamped edge); past e - 1 it repeats its last input (the other edge).
// Branch-free per stage: the index decides, so every lane runs the same instructions.
void cascade(JobDesc d, uint local, uint first, uint stages, float fraction, uint whole, bool odd,
             uint s, uint e, uint begin, uint end) {
  float w0[kSustainFuse], w1[kSustainFuse], w2[kSustainFuse], w3[kSustainFuse];
  int lags = 0;
  for (uint k = 0u; k < kSustainFuse; ++k) {
    w1[k] = 0.0;  // defined values for the idle steps (their outputs are never used)
    w2[k] = 0.0;
    w3[k] = 0.0;
    if (k < stages) lags += ((first + k) & 1u) == 0u ? 1 : 2;
  }
  int start = int(s), last = int(e) - 1;
  for (int t = start; t <= last + lags; ++t) {
    float v = source(odd, outIndex(d, local, uint(min(t, last))));
    int i = t;  // the frame v is, for the stage about to take it
    for (uint k = 0u; k < kSustainFuse; ++k) {
      if (k >= stages) continue;
      uint p = first + k;
      bool even = (p & 1u) == 0u;
      float x = i <= last ? v : w3[k];  // past the end: the last input again
      bool fill = i == start;
      w0[k] = w1[k];
      w1[k] = fill ? x : w2[k];
      w2[k] = fill ? x : w3[k];
      w3[k] = x;
      float filtered = 0.25 * (((w0[k] + w1[k]) + w2[k]) + w3[k]);
      float old = even ? w2[k] : w1[k];  // the tap at frame f itself
      float weight = p < whole ? 1.0 : fraction;
      v = weight == 1.0 ? filtered : (1.0 - weight) * old + weight * filtered;
      i -= even ? 1 : 2;  // the frame v is now: this stage's output
    }
    if (i >= int(begin) && i < int(end)) store(odd, outIndex(d, local, uint(i)), v);
  }
}

void main() {
  Lane l;
  if (!invocation(l)) return;
  JobDesc d = jobs[l.job];
  if (d.time >= 0.0) return;
  uint begin, end;
  frameWindow(d, begin, end);
  if (begin >= end) return;
  uint whole = uint(floor(d.repeats));
  float fraction = d.repeats - float(whole);
  uint passes = whole + (fraction > 0.0 ? 1u : 0u);
  uint groups = (passes + kSustainFuse - 1u) / kSustainFuse;
  uint g = pass.step;
  bool odd = (g & 1u) == 1u;  // odd steps read the envelope and write the output
  if (g < groups) {
    uint first = g * kSustainFuse;
    uint stages = min(kSustainFuse, passes - first);
    uint s = begin > kSustainHalo ? begin - kSustainHalo : 0u;
    uint e = min(end + kSustainHalo, d.frames);
    cascade(d, l.local, first, stages, fraction, whole, odd, s, e, begin, end);
  } else if (g == groups && (groups & 1u) == 1u) {
    for (uint f = begin; f < end; ++f)
      outputs[outIndex(d, l.local, f)] = envelope[outIndex(d, l.local, f)];
  }
}
