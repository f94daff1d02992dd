#version 450
// Step T, Sustained: the window-4 box filter applied rho_0 times (level 0, at most
// kSustainLevelPasses), the last pass fractional, then the spread passes of the levels above.
// Step `step` runs box passes [step * F, step * F + F) (F = kSustainFuse) of every part that
// has them, as a cascade of F stages in registers: each stage keeps its last taps and pair sums and
// hands each output straight to the next, so a channel is read once and written once per dispatch,
// a quad of frames at a time. The lanes index the chunk's sustain order (servedLane), where the
// host sorted the parts by their passes, and a step is one dispatch per cascade size its parts
// need, each over its own range of that order. Every lane runs all kStages stages of its
// dispatch's pipeline (2 to F): a stage past the part's last pass has weight 0, which passes its
// input through exactly (with the stage's lag), so the output does not depend on the size.
// Dispatches go from one buffer into the other, so a step's frame windows are independent. A part
// starts where its route says (kRouteSustainFromEnvelope; a channel modulatedBySustain starts in
// the input, a * x + b applied on load); one routed kRouteCopyBack (it starts in the output, with
// an odd group count G) has its result in the envelope after step G - 1 and copies it back at step
// G.
//
// The passes past level 0 (high rates, docs/algorithm.md) follow, one a dispatch, each from one
// buffer into the other, reading its 4 taps 4^level frames apart from the whole channel.
//
// Edges: a stage treats the first and last frame it streams as the clip's edges (taps clamped,
// docs/algorithm.md). At the clip's own first and last frame that is the definition; inside a
// long clip the window reads kSustainHalo frames more on each side, and since each stage spoils
// at most 2 frames per side, the frames it writes are exactly the unwindowed result.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "modifier_common.glsl"

// The cascade's stages: kSustainFuse, or fewer in a pipeline the host makes for a dispatch whose
// parts all run fewer passes in it (an even count whose lag is not a multiple of a quad).
layout(constant_id = 2) const uint kStages = kSustainFuse;

// Pass first + k has the parity of k (first is a multiple of kSustainFuse, which is even): an
// even pass averages taps f-2..f+1 and lags its input by 1 frame, an odd one f-1..f+2, by 2.
const int kLag = 3 * int(kStages) / 2;
const int kLagQuads = (kLag + int(kQuad) - 1) / int(kQuad);
// Frames the cascade's output waits so that it fills whole quads (host/modifier_kernels.cpp
// asserts it is not 0).
const int kDelay = kLagQuads * int(kQuad) - kLag;

// Stage k's state after its input frame i: the taps x[i-2], x[i-1], x[i] and the pair sums
// x[i-2] + x[i-1] and x[i-1] + x[i], so that the box sum of x[i-2..i+1] at the next frame costs
// two adds.
float w1[kStages], w2[kStages], w3[kStages];
float pairs0[kStages], pairs1[kStages];
float quarters[kStages];  // the weight / 4: 1/4 for a whole pass, less for the last, 0 past
float keeps[kStages];     // 1 - the weight: no select needed, weight 0 passes the tap through
float pending[kDelay];    // the cascade's last kDelay outputs
float held;               // the cascade's input, its last frame repeated past `last`

// Stage k takes input x of frame i (with `fill`, its first frame: the taps before it are x, the
// clamped edge) and returns its output, frame i - lag: the box average (taps f-2..f+1 when even,
// f-1..f+2 when odd) blended with the tap at f.
float step(uint k, float x, bool fill) {
  float newPair = (fill ? x : w3[k]) + x;  // x[i-1] + x[i]
  float sum = (fill ? newPair : pairs0[k]) + newPair;
  pairs0[k] = fill ? newPair : pairs1[k];
  pairs1[k] = newPair;
  w1[k] = fill ? x : w2[k];
  w2[k] = fill ? x : w3[k];
  w3[k] = x;
  float old = (k & 1u) == 0u ? w2[k] : w1[k];  // the tap at frame f itself
  return keeps[k] * old + quarters[k] * sum;
}

// Stage k at input frame i: before the stage's first frame `start` it idles; at `start` it
// fills; past `last` it repeats its last input (the other edge). Branch-free: every lane runs
// the same instructions.
float edgeStage(uint k, float v, int i, int start, int last) {
  return step(k, i <= last ? v : w3[k], i == start);
}

// The same for a frame no stage sees at an edge.
float innerStage(uint k, float x) {
  return step(k, x, false);
}

// Quad t through the cascade: the outputs of frames 4t - 4 * kLagQuads .. 4t + 3 - 4 * kLagQuads.
// With `edges` false, every stage's inputs this quad lie strictly after `start` and at or
// before `last` (cascade's middle loop), so the edge tests drop out.
vec4 cascadeQuad(vec4 x, int t, int start, int last, bool edges) {
  vec4 out4;
  [[unroll]] for (int j = 0; j < int(kQuad); ++j) {
    int i = t * int(kQuad) + j;
    if (edges) held = i <= last ? x[j] : held;
    float v = edges ? held : x[j];
    [[unroll]] for (uint k = 0u; k < kStages; ++k) {
      v = edges ? edgeStage(k, v, i, start, last) : innerStage(k, v);
      i -= (k & 1u) == 0u ? 1 : 2;
    }
    out4[j] = pending[0];
    [[unroll]] for (int n = 0; n + 1 < kDelay; ++n) pending[n] = pending[n + 1];
    pending[kDelay - 1] = v;
  }
  if (!edges) held = x[kQuad - 1u];
  return out4;
}

// Where a cascade reads: the output or the envelope buffer, or (the first group of a channel
// modulatedBySustain) the input, with step M's a * x + b applied on load.
struct Source {
  bool fromInput;
  bool fromEnvelope;
  float a;
  float b;
};

vec4 sourceQuad(Source src, JobDesc d, uint local, uint q) {
  if (src.fromInput) return src.a * inputQuad(d, local, q) + src.b;
  return loadQuad(src.fromEnvelope, d, local, q);
}

// Streams frames [start, last] through passes [first, first + F) and writes quads
// [qBegin, qEnd) of the other buffer: the quads near either edge with the edge tests, those
// between without.
void cascade(JobDesc d, uint local, Source src, uint first, uint whole, float fraction, int start,
             int last, uint qBegin, uint qEnd) {
  [[unroll]] for (uint k = 0u; k < kStages; ++k) {
    uint p = first + k;
    float weight = p < whole ? 1.0 : p == whole ? fraction : 0.0;
    quarters[k] = 0.25 * weight;
    keeps[k] = 1.0 - weight;
    w1[k] = 0.0;  // defined values for the idle steps (their outputs are never used)
    w2[k] = 0.0;
    w3[k] = 0.0;
    pairs0[k] = 0.0;
    pairs1[k] = 0.0;
  }
  [[unroll]] for (int n = 0; n < kDelay; ++n) pending[n] = 0.0;
  held = 0.0;
  int lastQuad = last / int(kQuad);
  int t = start / int(kQuad);
  int tEnd = int(qEnd) + kLagQuads;
  // The last stage's input lags kLag - 2 frames: from quad tInner on, every stage is past start.
  int tInner = min((start + kLag - 2) / int(kQuad) + 1, tEnd);
  int tOuter = max(tInner, min((last + 1) / int(kQuad), tEnd));  // 4t + 3 <= last before it
  for (; t < tInner; ++t) {
    vec4 out4 =
        cascadeQuad(sourceQuad(src, d, local, uint(min(t, lastQuad))), t, start, last, true);
    int q = t - kLagQuads;
    if (q >= int(qBegin) && q < int(qEnd)) storeQuad(!src.fromEnvelope, d, local, uint(q), out4);
  }
  for (; t < tOuter; ++t) {
    vec4 out4 = cascadeQuad(sourceQuad(src, d, local, uint(t)), t, start, last, false);
    int q = t - kLagQuads;
    if (q >= int(qBegin)) storeQuad(!src.fromEnvelope, d, local, uint(q), out4);
  }
  for (; t < tEnd; ++t) {
    vec4 out4 =
        cascadeQuad(sourceQuad(src, d, local, uint(min(t, lastQuad))), t, start, last, true);
    int q = t - kLagQuads;
    if (q >= int(qBegin) && q < int(qEnd)) storeQuad(!src.fromEnvelope, d, local, uint(q), out4);
  }
}

// Frame f of a channel's output (fromEnvelope false) or envelope, f clamped to the clip.
float frameAt(bool fromEnvelope, JobDesc d, uint local, int f) {
  uint c = uint(clamp(f, 0, int(d.frames) - 1));
  if (kChannelLayout != 0u) return loadQuad(fromEnvelope, d, local, c / kQuad)[c % kQuad];
  uint at = outIndex(d, local, c);
  return fromEnvelope ? envelope[at] : outputs[at];
}

// Pass s past level 0 over quads [qBegin, qEnd): taps f - 3h, f - h, f + h, f + 3h (h = half
// the level's stride), blended with the tap at f by the pass's weight; weight 0 copies, so
// that every part's passes end in the output.
void spreadPass(JobDesc d, uint local, uint s, uint qBegin, uint qEnd) {
  bool fromEnvelope = (s & 1u) == 1u;
  uint level = 1u + s / kSustainLevelPasses;
  int h = int(1u << (2u * level - 1u));
  float weight = s < d.spreadWhole ? 1.0 : s == d.spreadWhole ? d.spreadFraction : 0.0;
  float quarter = 0.25 * weight;
  float keep = 1.0 - weight;
  for (uint q = qBegin; q < qEnd; ++q) {
    vec4 out4 = loadQuad(fromEnvelope, d, local, q);
    if (weight > 0.0) {
      [[unroll]] for (int j = 0; j < int(kQuad); ++j) {
        int f = int(q * kQuad) + j;
        float sum =
            (frameAt(fromEnvelope, d, local, f - 3 * h) + frameAt(fromEnvelope, d, local, f - h)) +
            (frameAt(fromEnvelope, d, local, f + h) + frameAt(fromEnvelope, d, local, f + 3 * h));
        out4[j] = keep * out4[j] + quarter * sum;
      }
    }
    storeQuad(!fromEnvelope, d, local, q, out4);
  }
}

void main() {
  Lane l;
  JobDesc d;
  if (!servedLane(true, l, d)) return;
  uint begin, end;
  frameWindow(d, begin, end);
  if (begin >= end) return;
  uint qBegin = begin / kQuad;  // the host starts every window on a quad
  uint qEnd = (end + kQuad - 1u) / kQuad;
  uint whole;
  float fraction;
  sustainPasses(d, whole, fraction);
  uint g = pass.step;
  bool fromEnvelope = ((g & 1u) == 1u) != routed(d, kRouteSustainFromEnvelope);
  if (g < d.sustainGroups) {
    uint s = begin > kSustainHalo ? begin - kSustainHalo : 0u;
    uint e = min(end + kSustainHalo, d.frames);
    Source src;
    src.fromInput = g == 0u && modulatedBySustain(d, l.ch);
    src.fromEnvelope = fromEnvelope;
    src.a = 1.0;
    src.b = 0.0;
    if (src.fromInput) channelFunction(l.ch, d, src.a, src.b);
    cascade(d, l.local, src, g * kSustainFuse, whole, fraction, int(s), int(e) - 1, qBegin, qEnd);
    return;
  }
  bool copyBack = routed(d, kRouteCopyBack);
  if (g == d.sustainGroups && copyBack) {
    for (uint q = qBegin; q < qEnd; ++q)
      storeQuad(false, d, l.local, q, loadQuad(true, d, l.local, q));
    return;
  }
  uint s = g - d.sustainGroups - (copyBack ? 1u : 0u);  // y is in the output from here on
  if (s < spreadSteps(d)) spreadPass(d, l.local, s, qBegin, qEnd);
}
