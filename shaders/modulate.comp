#version 450
// Step M: y = a * x + b per channel, and the channel statistics later passes need.
#extension GL_GOOGLE_include_directive : require
#include "modifier_common.glsl"

void main() {
  uint job, ch;
  if (!invocation(job, ch)) return;
  JobDesc d = jobs[job];
  float a, b;
  channelFunction(ch, d, a, b);
  float peak = 0.0;
  float xmin = inputs[inIndex(d, ch, 0u)];
  float xmax = xmin;
  for (uint f = 0u; f < d.frames; ++f) {
    float x = inputs[inIndex(d, ch, f)];
    float y = a * x + b;
    outputs[outIndex(d, ch, f)] = y;
    peak = max(peak, abs(y));
    xmin = min(xmin, x);
    xmax = max(xmax, x);
  }
  stats[d.statsBase + ch] = ChannelStats(peak, xmin, xmax, 0.0);
}
