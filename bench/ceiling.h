#pragma once
// The device's ceilings, for the benchmarks: copy bandwidth in several access shapes and through
// vkCmdCopyBuffer, host memcpy, and arithmetic peaks. Every rate is the best of `repeats` runs,
// timed by GPU timestamps around the work (memcpy: steady_clock); every copy is checked bytewise
// and every arithmetic result against the host before it is timed.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "host/vk/context.h"

namespace facemote::bench {

// One measured rate: bytes read + written per second for copies, operations per second for
// arithmetic. `shader` is false for vkCmdCopyBuffer and memcpy.
struct Ceiling {
  std::string name;
  double rate = 0;
  bool shader = true;
};

// vkCmdCopyBuffer and every shape of shaders/bench_copy.comp over `bytes` (within one binding:
// see copyBytesLimit). Throws std::runtime_error naming the shape whose copy came back wrong.
std::vector<Ceiling> measureCopies(const vk::Context& context, std::size_t bytes, int repeats);
// The largest copy measureCopies takes on this device: one storage binding, one texel view.
std::size_t copyBytesLimit(const vk::Context& context);
// The best shader copy among `copies`, and the vkCmdCopyBuffer entry (rate 0 when absent).
Ceiling bestShaderCopy(const std::vector<Ceiling>& copies);
Ceiling copyBufferRate(const std::vector<Ceiling>& copies);

// memcpy of `bytes` on one host thread, bytes read + written per second.
double memcpyRate(std::size_t bytes, int repeats);

// Operations per second of each operation of shaders/bench_arith.comp (fma, pow, sin, exp2) over
// `items` vec4 items of `steps` steps each. Throws std::runtime_error on a wrong result.
std::vector<Ceiling> measureArithmetic(const vk::Context& context, std::uint32_t items,
                                       std::uint32_t steps, int repeats);

// "load 1.23 0.98 0.75" from /proc/loadavg (or "load unknown"): printed beside every figure.
std::string loadAverage();

}  // namespace facemote::bench
