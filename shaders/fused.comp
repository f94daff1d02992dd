#version 450
// Steps M, A, F and T(Quick) in one pass, for the parts the host marked fused (JobDesc::fused):
// each input sample is read once and each output written once. y = a * x + b on the fly; the
// peak of y is max(|a * xmin + b|, |a * xmax + b|), y being affine in x (the input's range from
// the stats, written by the host); the envelope slides over a ring of the y of frames
// f - r0 - 1 .. f + r0 + 1 exactly as analyze.comp slides over the output buffer, so the result
// does not depend on where a dispatch's frame window starts.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

const int kRingMask = int(kFusedRing) - 1;

float ring[kFusedRing];  // y of frame g at ring[g & kRingMask]

// The part's channel and its F_m, read through by every frame.
struct Stream {
  JobDesc d;
  uint local;
  float a;
  float b;
};

float magnitude(int g) {
  return abs(ring[g & kRingMask]);
}

// The max of |y| over [lo, hi] (all in the ring) into m, and the last frame holding it into at.
void ringMax(int lo, int hi, out float m, out int at) {
  m = 0.0;
  at = lo;
  for (int g = lo; g <= hi; ++g) {
    float v = magnitude(g);
    if (v >= m) {
      m = v;
      at = g;
    }
  }
}

// Step M alone, for parts that use no envelope.
void modulateOnly(Stream s, uint begin, uint end) {
  for (uint f = begin; f < end; ++f) {
    outputs[outIndex(s.d, s.local, f)] = s.a * inputs[inIndex(s.d, s.local, f)] + s.b;
  }
}

// Steps M, A, F (when `free`) and Quick (when time > 0) over frames [begin, end).
void streamEnvelope(Stream s, uint ch, bool free, int begin, int end) {
  JobDesc d = s.d;
  ChannelStats st = stats[d.statsBase + s.local];
  float epsI = intensityThreshold(d, max(abs(s.a * st.xmin + s.b), abs(s.a * st.xmax + s.b)));
  float strength = free ? -d.flow * model.freeAmplitude : 0.0;
  float phase = regionPhase(model.region[ch]);
  float gain = max(d.time, 0.0) * (model.nMax - 1.0);
  int r0 = int(floor(d.radius));
  float phi = d.radius - float(r0);
  int last = int(d.frames) - 1;
  for (int g = max(begin - r0 - 1, 0); g <= min(begin + r0, last); ++g) {
    ring[g & kRingMask] = s.a * inputs[inIndex(d, s.local, uint(g))] + s.b;
  }
  float inner;  // max over |g - f| <= r0
  int at;       // the last frame in the ring holding it
  ringMax(max(begin - r0, 0), min(begin + r0, last), inner, at);
  float entering = 0.0;  // |y| of frame f + r0, from the frame before
  for (int f = begin; f < end; ++f) {
    int ahead = f + r0 + 1;
    float yAhead = 0.0;  // y of frame ahead, 0 past the clip (no |y| is below it)
    if (ahead <= last) {
      yAhead = s.a * inputs[inIndex(d, s.local, uint(ahead))] + s.b;
      ring[ahead & kRingMask] = yAhead;  // overwrites frame ahead - kFusedRing < f - r0 - 1
    }
    if (f > begin) {
      if (f + r0 <= last && entering >= inner) {
        inner = entering;
        at = f + r0;
      }
      if (at < f - r0) ringMax(f - r0, min(f + r0, last), inner, at);
    }
    float outer = max(inner, abs(yAhead));  // max over |g - f| <= r0 + 1
    if (f - r0 - 1 >= 0) outer = max(outer, magnitude(f - r0 - 1));
    entering = abs(yAhead);
    float e = (1.0 - phi) * inner + phi * outer;
    float y = ring[f & kRingMask];
    if (free) y += freeMovement(d, uint(f), e, epsI, strength, phase);
    outputs[outIndex(d, s.local, uint(f))] = quickened(y, e, gain * gate(e, epsI));
  }
}

void main() {
  Lane l;
  if (!invocation(l)) return;
  Stream s;
  s.d = jobs[l.job];
  s.local = l.local;
  if (s.d.fused == 0u) return;
  uint begin, end;
  frameWindow(s.d, begin, end);
  if (begin >= end) return;
  channelFunction(l.ch, s.d, s.a, s.b);
  bool free = s.d.flow < 0.0 && model.region[l.ch] != kRegionNone;
  if (s.d.time > 0.0 || free) {
    streamEnvelope(s, l.ch, free, int(begin), int(end));
  } else {
    modulateOnly(s, begin, end);
  }
}
