#version 450
// Steps M, A, F and T(Quick) in one pass, for the parts the host routed here (kRouteFused or
// kRouteFusedWide) whose envelope radius r0 = floor(radius) is this pipeline's kRadius (the host
// builds one pipeline per r0 a run meets; parts without an envelope run in the dispatch whose
// PassConstants::step is 1): each input quad is read once and each output quad written once.
// y = a * x + b on the fly; the peak of y is max(|a * xmin + b|, |a * xmax + b|), y being affine
// in x (the input's range from the stats, written by the host). The envelope of frame f needs |y|
// of frames f - r0 - 1 .. f + r0 + 1: a window of |y| of frames 4q - kReach .. 4q + 3 + kReach
// slides over the channel a quad at a time, in registers (every index is a constant once the
// loops unroll), and the four frames' window maxima share their common core (envelopeMaxima).
// Frames outside the clip count as |y| = 0 (no |y| is below it), so the result does not depend
// on where a dispatch's window starts.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "modifier_common.glsl"

// The envelope's r0 this pipeline serves (0 .. kFusedReachWide - 1), and the window's
// half-width: r0 + 1 rounded up to a quad.
layout(constant_id = 2) const uint kRadius = 0u;
const uint kReachQuads = (kRadius + kQuad) / kQuad;
const uint kReach = kReachQuads * kQuad;
const uint kSpan = 2u * kReach + kQuad;

float magnitudes[kSpan];    // |y| of frames 4q - kReach .. 4q + 3 + kReach
vec4 ys[kReachQuads + 1u];  // y of quads q .. q + kReachQuads

// The part's channel and its F_m, read through by every frame.
struct Stream {
  JobDesc d;
  uint local;
  float a;
  float b;
};

uint quadCount(JobDesc d) {
  return (d.frames + kQuad - 1u) / kQuad;
}

// Slides the window on by quad p (p may lie outside the clip: its |y| are 0 then).
void push(Stream s, int p) {
  vec4 y = vec4(0.0);
  vec4 m = vec4(0.0);
  if (p >= 0 && uint(p) < quadCount(s.d)) {
    y = s.a * inputQuad(s.d, s.local, uint(p)) + s.b;
    [[unroll]] for (uint j = 0u; j < kQuad; ++j) {
      m[j] = uint(p) * kQuad + j < s.d.frames ? abs(y[j]) : 0.0;
    }
  }
  [[unroll]] for (uint i = 0u; i < kSpan - kQuad; ++i) magnitudes[i] = magnitudes[i + kQuad];
  [[unroll]] for (uint j = 0u; j < kQuad; ++j) magnitudes[kSpan - kQuad + j] = m[j];
  [[unroll]] for (uint i = 0u; i < kReachQuads; ++i) ys[i] = ys[i + 1u];
  ys[kReachQuads] = y;
}

// The max of magnitudes[lo .. hi] (0 when empty: every magnitude is at least 0).
float windowMax(uint lo, uint hi) {
  float m = 0.0;
  [[unroll]] for (uint i = lo; i <= hi; ++i) m = max(m, magnitudes[i]);
  return m;
}

// The quad's max |y| within r0 of each frame (`inner`) and within r0 + 1 (`outer`), van Herk's
// way: frame j's window is [lo + j, lo + j + 2 r0], so all four share the core [lo + 3, lo + 2 r0]
// and differ by a suffix of [lo, lo + 2] and a prefix of [lo + 2 r0 + 1, lo + 2 r0 + 3]: about
// 2 r0 + 20 maxima a quad, where each frame's own window would take 2 r0 + 2. Exact: a max of the
// same values in any order is the same float.
void envelopeMaxima(out vec4 inner, out vec4 outer) {
  const uint lo = kReach - kRadius;  // frame 0's window starts at frame 4q - r0
  if (kRadius == 0u) {
    inner = vec4(magnitudes[lo], magnitudes[lo + 1u], magnitudes[lo + 2u], magnitudes[lo + 3u]);
  } else {
    const uint hi = lo + 2u * kRadius;    // frame 0's window ends at frame 4q + r0
    float core = windowMax(lo + 3u, hi);  // empty (0) when r0 = 1
    float left2 = magnitudes[lo + 2u];
    float left1 = max(magnitudes[lo + 1u], left2);
    float right1 = magnitudes[hi + 1u];
    float right2 = max(right1, magnitudes[hi + 2u]);
    inner = vec4(max(max(magnitudes[lo], left1), core), max(max(left1, core), right1),
                 max(max(left2, core), right2), max(core, max(right2, magnitudes[hi + 3u])));
  }
  [[unroll]] for (uint j = 0u; j < kQuad; ++j) {
    float rim = max(magnitudes[lo + j - 1u], magnitudes[lo + j + 2u * kRadius + 1u]);
    outer[j] = max(inner[j], rim);
  }
}

// Step M alone, for parts that use no envelope.
void modulateOnly(Stream s, bool toEnvelope, uint qBegin, uint qEnd) {
  for (uint q = qBegin; q < qEnd; ++q) {
    storeQuad(toEnvelope, s.d, s.local, q, s.a * inputQuad(s.d, s.local, q) + s.b);
  }
}

// Steps M, A, F (when `free`) and Quick (when time > 0) over quads [qBegin, qEnd).
void streamEnvelope(Stream s, uint ch, bool free, bool toEnvelope, uint qBegin, uint qEnd) {
  JobDesc d = s.d;
  ChannelStats st = stats[d.statsBase + s.local];
  float epsI = intensityThreshold(d, max(abs(s.a * st.xmin + s.b), abs(s.a * st.xmax + s.b)));
  float inverseEpsI = epsI > 0.0 ? 1.0 / epsI : 0.0;
  float strength = free ? -d.flow * model.freeAmplitude : 0.0;
  float phase = regionPhase(model.region[ch]);
  float gain = max(d.time, 0.0) * (model.nMax - 1.0);
  float phi = d.radius - float(kRadius);
  vec3 cosTurn, sinTurn;
  sineTurns(d, cosTurn, sinTurn);
  [[unroll]] for (uint i = 0u; i < kSpan; ++i) magnitudes[i] = 0.0;
  for (int p = int(qBegin) - int(kReachQuads); p < int(qBegin + kReachQuads); ++p) push(s, p);
  for (uint q = qBegin; q < qEnd; ++q) {
    push(s, int(q + kReachQuads));
    vec4 out4, inner, outer;
    vec4 sines = free ? quadSines(d, q, phase, cosTurn, sinTurn) : vec4(0.0);
    envelopeMaxima(inner, outer);
    [[unroll]] for (uint j = 0u; j < kQuad; ++j) {
      float e = envelopeOf(inner[j], outer[j], phi);
      float g = gateBy(e, epsI, inverseEpsI);
      float y = freeMoved(ys[0][j], strength, e, g, sines[j]);  // strength 0 unless free
      out4[j] = quickened(y, e, gain * g);
    }
    storeQuad(toEnvelope, d, s.local, q, out4);
  }
}

void main() {
  Lane l;
  Stream s;
  if (!invocation(l, s.d)) return;
  s.local = l.local;
  if (!routed(s.d, kRouteFused | kRouteFusedWide) || modulatedBySustain(s.d, l.ch)) return;
  if (partNeedsEnvelope(s.d) ? fusedRadius(s.d) != kRadius : pass.step == 0u) return;
  uint begin, end;
  frameWindow(s.d, begin, end);
  if (begin >= end) return;
  uint qBegin = begin / kQuad;  // the host starts every window on a quad
  uint qEnd = (end + kQuad - 1u) / kQuad;
  channelFunction(l.ch, s.d, s.a, s.b);
  bool free = freeChannel(s.d, l.ch);
  bool toEnvelope = routed(s.d, kRouteSustainFromEnvelope);
  if (needsEnvelope(s.d, l.ch)) {
    streamEnvelope(s, l.ch, free, toEnvelope, qBegin, qEnd);
  } else {
    modulateOnly(s, toEnvelope, qBegin, qEnd);
  }
}
