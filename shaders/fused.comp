#version 450
// Steps M, A, F and T(Quick) in one pass, for the parts the host routed here (kRouteFused or
// kRouteFusedWide, by the reach their envelope needs):
// each input quad is read once and each output quad written once. y = a * x + b on the fly; the
// peak of y is max(|a * xmin + b|, |a * xmax + b|), y being affine in x (the input's range from
// the stats, written by the host). The envelope of frame f needs |y| of frames f - r0 - 1 ..
// f + r0 + 1: a window of |y| of frames 4q - kReach .. 4q + 3 + kReach slides over the
// channel a quad at a time, in registers (every index is a constant once the loops unroll), and
// each frame's inner and outer maxima are picked from it by r0. Frames outside the clip count as
// |y| = 0 (no |y| is below it), so the result does not depend on where a dispatch's window starts.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "modifier_common.glsl"

// The window's half-width: kFusedReach or kFusedReachWide; this pipeline serves the parts whose
// route names it.
layout(constant_id = 2) const uint kReach = kFusedReach;
const uint kRoute = kReach == kFusedReach ? kRouteFused : kRouteFusedWide;
const uint kReachQuads = kReach / kQuad;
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

// E of frame 4q + j from the window: its max |y| within r0 and within r0 + 1 (envelopeOf).
float envelopeAt(uint j, int r0, float phi) {
  uint c = kReach + j;
  float inner = magnitudes[c];
  float rim = 0.0;  // max |y| at distance r0 + 1
  [[unroll]] for (uint k = 1u; k <= kReach; ++k) {
    float m = max(magnitudes[c - k], magnitudes[c + k]);
    inner = int(k) <= r0 ? max(inner, m) : inner;
    rim = int(k) == r0 + 1 ? m : rim;
  }
  return envelopeOf(inner, max(inner, rim), phi);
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
  int r0 = int(floor(d.radius));
  float phi = d.radius - float(r0);
  vec3 cosTurn, sinTurn;
  sineTurns(d, cosTurn, sinTurn);
  [[unroll]] for (uint i = 0u; i < kSpan; ++i) magnitudes[i] = 0.0;
  for (int p = int(qBegin) - int(kReachQuads); p < int(qBegin + kReachQuads); ++p) push(s, p);
  for (uint q = qBegin; q < qEnd; ++q) {
    push(s, int(q + kReachQuads));
    vec4 out4;
    vec4 sines = free ? quadSines(d, q, phase, cosTurn, sinTurn) : vec4(0.0);
    [[unroll]] for (uint j = 0u; j < kQuad; ++j) {
      float e = envelopeAt(j, r0, phi);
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
  if (!routed(s.d, kRoute) || modulatedBySustain(s.d, l.ch)) return;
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
