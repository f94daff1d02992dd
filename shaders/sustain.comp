#version 450
// Step T, Sustained: the window-4 box filter applied rho = e * K times, the last pass fractional.
// Dispatch `step` runs box passes [step * F, step * F + F) (F = kSustainFuse) of every part that
// has them, as a cascade of F stages in registers: each stage keeps its last four inputs and hands
// each output straight to the next, so a channel is read once and written once per dispatch.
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

float source(bool fromEnvelope, uint at) { return fromEnvelope ? envelope[at] : outputs[at]; }

void store(bool toOutput, uint at, float v) {
  if (toOutput) {
    outputs[at] = v;
  } else {
    envelope[at] = v;
  }
}

// Streams frames [s, e) through passes [first, first + stages) and writes frames [begin, end).
// Stage k's taps are w0..w3[k]; got[k] counts what it has received, front pads included: a pass
// averages taps f-2..f+1 when even (two front pads, one back) and f-1..f+2 when odd (one, two).
void cascade(JobDesc d, uint local, uint first, uint stages, float fraction, uint whole, bool odd,
             uint s, uint e, uint begin, uint end) {
  float w0[kSustainFuse], w1[kSustainFuse], w2[kSustainFuse], w3[kSustainFuse];
  uint got[kSustainFuse];
  for (uint k = 0u; k < kSustainFuse; ++k) got[k] = 0u;
  uint total = (e - s) + 3u;  // elements each stage receives; it emits total - 3 outputs
  uint next = s;              // the next frame stage 0 reads
  uint emitted = 0u;          // outputs of the last stage so far: frames s, s + 1, ...
  while (emitted < e - s) {
    bool has = next < e;
    float v = has ? source(odd, outIndex(d, local, next)) : 0.0;
    next += has ? 1u : 0u;
    bool upstreamDone = !has;  // stage 0's upstream is done once every frame has been read
    for (uint k = 0u; k < kSustainFuse; ++k) {
      if (k >= stages) continue;
      uint p = first + k;
      bool even = (p & 1u) == 0u;
      bool push = has || (upstreamDone && got[k] > 0u && got[k] < total);
      float x = has ? v : w3[k];  // a back pad repeats the last input
      has = false;
      if (push) {
        if (got[k] == 0u) {
          w1[k] = x;  // the front pads and the first input
          w2[k] = x;
          w3[k] = x;
          got[k] = even ? 3u : 2u;
        } else {
          w0[k] = w1[k];
          w1[k] = w2[k];
          w2[k] = w3[k];
          w3[k] = x;
          got[k] += 1u;
        }
        if (got[k] >= 4u) {
          float filtered = 0.25 * (((w0[k] + w1[k]) + w2[k]) + w3[k]);
          float old = even ? w2[k] : w1[k];  // the tap at frame f itself
          float weight = p < whole ? 1.0 : fraction;
          v = weight == 1.0 ? filtered : (1.0 - weight) * old + weight * filtered;
          has = true;
        }
      }
      upstreamDone = got[k] >= total;
    }
    if (has) {
      uint f = s + emitted;
      if (f >= begin && f < end) store(odd, outIndex(d, local, f), v);
      emitted += 1u;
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
    for (uint f = begin; f < end; ++f) outputs[outIndex(d, l.local, f)] = envelope[outIndex(d, l.local, f)];
  }
}
