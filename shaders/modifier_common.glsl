// Bindings, push constants and the per-(job, channel) helpers every modifier pass shares: one
// helper per modifier step, which every pass that runs the step calls. One invocation streams one
// channel of one job (docs/vulkan.md explains the kernel shape).
#include "modifier_layout.h"

layout(local_size_x_id = 0) in;
// 1 for the channel layout (JobDesc::frameStride = 1): a quad of frames is one vec4 there.
layout(constant_id = 1) const uint kChannelLayout = 0;

layout(std430, binding = kBindingInput) readonly buffer Input {
  float inputs[];
};
layout(std430, binding = kBindingOutput) buffer Output {
  float outputs[];
};
layout(std430, binding = kBindingEnvelope) buffer Envelope {
  float envelope[];
};
// Output and envelope as quads, for writes in the channel layout (blocks may alias a binding).
layout(std430, binding = kBindingOutput) buffer OutputQuads {
  vec4 outputQuads[];
};
layout(std430, binding = kBindingEnvelope) buffer EnvelopeQuads {
  vec4 envelopeQuads[];
};
// Input, output and envelope once more as RGBA32F texels, one a quad: reads go through these in
// the channel layout, since llvmpipe gathers texels in straight-line code where a storage-buffer
// read costs a loop over the lanes (docs/vulkan.md, "Texel reads").
layout(binding = kBindingInputTexels) uniform samplerBuffer inputTexels;
layout(binding = kBindingOutputTexels) uniform samplerBuffer outputTexels;
layout(binding = kBindingEnvelopeTexels) uniform samplerBuffer envelopeTexels;

// The JobDescs as words (loadJob), six uvec4 each.
layout(std430, binding = kBindingJobs) readonly buffer Jobs {
  uvec4 jobWords[];
};
layout(std430, binding = kBindingStats) buffer Stats {
  ChannelStats stats[];
};
layout(std430, binding = kBindingModel) readonly buffer Model {
  ModelTables model;
};

layout(push_constant) uniform Pass {
  PassConstants pass;
};

const float kTwoPi = 6.28318530717958647692;

// One invocation's work: channel `ch` (0..50, indexes the model) of job part `job`, which is its
// part-local channel `local` (indexes the part's data and stats).
struct Lane {
  uint job;
  uint ch;
  uint local;
};

// Job part i, in six vec4 reads rather than 24 word reads: lavapipe pays per buffer access
// (modifier_layout.h asserts the word offsets).
JobDesc loadJob(uint i) {
  uvec4 w0 = jobWords[i * 6u], w1 = jobWords[i * 6u + 1u], w2 = jobWords[i * 6u + 2u];
  uvec4 w3 = jobWords[i * 6u + 3u], w4 = jobWords[i * 6u + 4u], w5 = jobWords[i * 6u + 5u];
  vec4 f2 = uintBitsToFloat(w2), f3 = uintBitsToFloat(w3), f4 = uintBitsToFloat(w4);
  JobDesc d;
  d.inBase = w0.x;
  d.outBase = w0.y;
  d.frames = w0.z;
  d.statsBase = w0.w;
  d.firstChannel = w1.x;
  d.channels = w1.y;
  d.chStride = w1.z;
  d.frameStride = w1.w;
  d.space = f2.x;
  d.weight = f2.y;
  d.time = f2.z;
  d.flow = f2.w;
  d.radius = f3.x;
  d.repeats = f3.y;
  d.cyclesHi = float[3](f3.z, f3.w, f4.x);
  d.cyclesLo = float[3](f4.y, f4.z, f4.w);
  d.route = w5.x;
  d.sustainGroups = w5.y;
  d.spreadWhole = w5.z;
  d.spreadFraction = uintBitsToFloat(w5.w);
  return d;
}

// This invocation's lane and its job part; false past the end of the dispatch or the part's
// channels. Groups are numbered row by row, so a 2-D grid (vk::gridFor's y spill) lifts
// maxComputeWorkGroupCount[0].
// `ordered` (sustain.comp): place firstPart + i of the chunk's sustain order serves the part
// whose index it holds.
bool servedLane(bool ordered, out Lane lane, out JobDesc d) {
  uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  uint id = group * gl_WorkGroupSize.x + gl_LocalInvocationID.x;
  uint place = pass.firstPart + id / kChannels;
  lane.local = id % kChannels;
  if (id / kChannels >= pass.jobCount) return false;
  uint word = pass.orderWords + place;
  lane.job = ordered ? jobWords[word / 4u][word % 4u] : place;
  d = loadJob(lane.job);
  lane.ch = d.firstChannel + lane.local;
  return lane.local < d.channels;
}

bool invocation(out Lane lane, out JobDesc d) {
  return servedLane(false, lane, d);
}

// Whether the host routed the part through `flag` (a kRoute* flag).
bool routed(JobDesc d, uint flag) {
  return (d.route & flag) != 0u;
}

// The frames [begin, end) of this dispatch's window that lie in the part's clip.
void frameWindow(JobDesc d, out uint begin, out uint end) {
  begin = pass.frameBegin;
  end = min(pass.frameEnd, d.frames);
}

uint inIndex(JobDesc d, uint local, uint f) {
  return d.inBase + local * d.chStride + f * d.frameStride;
}
uint outIndex(JobDesc d, uint local, uint f) {
  return d.outBase + local * d.chStride + f * d.frameStride;
}

// Quad q of a channel whose row starts at `base` (inBase or outBase), in the channel layout.
uint quadIndex(uint base, JobDesc d, uint local, uint q) {
  return (base + local * d.chStride) / kQuad + q;
}

// Frames 4q .. 4q + 3 of a channel (rows are padded to whole quads: docs/vulkan.md). In the
// channel layout one texel fetch: llvmpipe gathers texels without its per-lane loop.
vec4 inputQuad(JobDesc d, uint local, uint q) {
  if (kChannelLayout != 0u) return texelFetch(inputTexels, int(quadIndex(d.inBase, d, local, q)));
  vec4 x;
  for (uint j = 0u; j < kQuad; ++j) x[j] = inputs[inIndex(d, local, q * kQuad + j)];
  return x;
}

// The quad q of the output (fromEnvelope false) or of the envelope buffer.
vec4 loadQuad(bool fromEnvelope, JobDesc d, uint local, uint q) {
  if (kChannelLayout != 0u) {
    int at = int(quadIndex(d.outBase, d, local, q));
    return fromEnvelope ? texelFetch(envelopeTexels, at) : texelFetch(outputTexels, at);
  }
  vec4 y;
  for (uint j = 0u; j < kQuad; ++j) {
    uint at = outIndex(d, local, q * kQuad + j);
    y[j] = fromEnvelope ? envelope[at] : outputs[at];
  }
  return y;
}

void storeQuad(bool toEnvelope, JobDesc d, uint local, uint q, vec4 y) {
  if (kChannelLayout != 0u) {
    uint at = quadIndex(d.outBase, d, local, q);
    if (toEnvelope) {
      envelopeQuads[at] = y;
    } else {
      outputQuads[at] = y;
    }
    return;
  }
  for (uint j = 0u; j < kQuad; ++j) {
    uint at = outIndex(d, local, q * kQuad + j);
    if (toEnvelope) {
      envelope[at] = y[j];
    } else {
      outputs[at] = y[j];
    }
  }
}

// Step T's Sustained passes at level 0 as whole box passes and the last one's fraction (the host
// counts the groups of passes they take: JobDesc::sustainGroups).
void sustainPasses(JobDesc d, out uint whole, out float fraction) {
  whole = uint(floor(d.repeats));
  fraction = d.repeats - float(whole);
}

// sustain.comp's dispatches for the passes past level 0: one a pass, rounded up to even so that
// they end where they start, in the output (the host's sustainSpreadSteps counts the same).
uint spreadSteps(JobDesc d) {
  uint passes = d.spreadWhole + (d.spreadFraction > 0.0 ? 1u : 0u);
  return passes + (passes & 1u);
}

// Whether channel ch of a part gets Free movements (step F).
bool freeChannel(JobDesc d, uint ch) {
  return d.flow < 0.0 && model.region[ch] != kRegionNone;
}

// Whether channel ch needs step A's envelope: for Quick, or for its Free movement.
bool needsEnvelope(JobDesc d, uint ch) {
  return d.time > 0.0 || freeChannel(d, ch);
}

// Whether any channel of the part needs the envelope (routeJob's test on the host).
bool partNeedsEnvelope(JobDesc d) {
  return d.time > 0.0 || d.flow < 0.0;
}

// The r0 = floor(radius) a fused part with an envelope carries in its route (routeJob).
uint fusedRadius(JobDesc d) {
  return d.route >> kRouteRadiusShift;
}

// A fused part's channel whose y is a * x + b alone and which Sustained then filters:
// sustain.comp's first group modulates it as it reads the input, and fused.comp leaves it alone
// (saving a write and a read of it). (A Sustained part has no Quick: only Free needs an envelope.)
bool modulatedBySustain(JobDesc d, uint ch) {
  return routed(d, kRouteSustainModulates) && !freeChannel(d, ch);
}

// Strength in [0, 1] of Effort element k (docs/algorithm.md, "Effort elements").
float elementStrength(JobDesc d, uint k) {
  float v = k < 2u ? d.space : k < 4u ? d.weight : k < 6u ? d.time : d.flow;
  return (k % 2u) == 0u ? max(0.0, -v) : max(0.0, v);
}

// Channel c's slope and offset at element k's extreme: a primary's own row, or the blend of the
// primaries' deviations from the identity for a secondary (step M, "secondary blending"), as
// packModel computed them in double.
void channelExtreme(uint c, uint k, out float slope, out float offset) {
  slope = model.slope[c * kElements + k];
  offset = model.offset[c * kElements + k];
}

// a and b of F_m: the largest enlargement plus the largest reduction among the four parameters'
// interpolated functions (step M).
void channelFunction(uint c, JobDesc d, out float a, out float b) {
  float upA = 0.0, downA = 0.0, upB = 0.0, downB = 0.0;
  for (uint p = 0u; p < 4u; ++p) {
    float e0 = elementStrength(d, 2u * p);
    float e1 = elementStrength(d, 2u * p + 1u);
    uint k = e0 > 0.0 ? 2u * p : 2u * p + 1u;
    float e = max(e0, e1);
    float slope, offset;
    channelExtreme(c, k, slope, offset);
    float da = e * (slope - 1.0);
    float db = e * offset;
    upA = max(upA, da);
    downA = min(downA, da);
    upB = max(upB, db);
    downB = min(downB, db);
  }
  a = 1.0 + upA + downA;
  b = upB + downB;
}

// Step A's envelope E of a frame: the max |y| within r0 frames (`inner`) and within r0 + 1
// (`outer`), blended by the radius' fraction phi.
float envelopeOf(float inner, float outer, float phi) {
  return (1.0 - phi) * inner + phi * outer;
}

// Intensity threshold eps_i of a channel (step A, eq. 1a).
float intensityThreshold(JobDesc d, float peak) {
  return (1.0 + model.kAlpha * d.flow) * model.epsI0 * peak;
}

// The gate G in [0, 1] for envelope value e (step A).
float gate(float e, float epsI) {
  return epsI > 0.0 ? clamp((e - epsI) / epsI, 0.0, 1.0) : 0.0;
}

// The same with 1 / epsI given: a multiply a frame instead of a divide, for streaming passes.
float gateBy(float e, float epsI, float inverse) {
  return epsI > 0.0 ? clamp(e * inverse - 1.0, 0.0, 1.0) : 0.0;
}

float regionPhase(uint region) {
  return region == kRegionBrows        ? model.phaseBrows
         : region == kRegionCornerLips ? model.phaseCornerLips
                                       : model.phaseCheeks;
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

// Step F: y plus the Free movement for envelope value e, gate g and the sine of the frame's
// phase (strength = -flow * the Free amplitude).
float freeMoved(float y, float strength, float e, float g, float sine) {
  return y + strength * e * g * sine;
}

// The Free sine at frame f.
float freeSine(JobDesc d, uint f, float phase) {
  return sin(kTwoPi * sineCycles(d, f, phase));
}

// The Free sine's turn over j = 1, 2, 3 frames, as cos and sin of 2 pi j (nu / fps).
void sineTurns(JobDesc d, out vec3 cosTurn, out vec3 sinTurn) {
  float perFrame = d.cyclesHi[0] + d.cyclesLo[0];  // fract(nu / fps)
  vec3 angles = kTwoPi * perFrame * vec3(1.0, 2.0, 3.0);
  cosTurn = cos(angles);
  sinTurn = sin(angles);
}

// The Free sine at frames 4q .. 4q + 3: one sin and one cos of the first frame's phase, turned
// by angle addition for the other three (a sine costs llvmpipe some 30 instructions; the error
// added is a few float roundings, docs/conformance.md).
vec4 quadSines(JobDesc d, uint q, float phase, vec3 cosTurn, vec3 sinTurn) {
  float angle = kTwoPi * sineCycles(d, q * kQuad, phase);
  float s = sin(angle);
  float c = cos(angle);
  return vec4(s, vec3(s) * cosTurn + vec3(c) * sinTurn);
}

// Step T's Quick (eq. 3) of y for envelope value e and exponent n - 1.
float quickened(float y, float e, float exponent) {
  if (e <= 0.0 || exponent == 0.0) return y;
  float ratio = min(abs(y) / e, 1.0);
  // GLSL's pow(x, y) is undefined for x = 0 (and y <= 0); y = 0 there, so the result is 0.
  return ratio > 0.0 ? y * pow(ratio, exponent) : 0.0;
}
