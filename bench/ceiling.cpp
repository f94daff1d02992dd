#include "bench/ceiling.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <stdexcept>

#include "host/vk/buffer.h"
#include "host/vk/buffer_view.h"
#include "host/vk/command.h"
#include "host/vk/descriptor.h"
#include "host/vk/group_count.h"
#include "host/vk/pipeline.h"
#include "host/vk/timestamp.h"
#include "host/vk/transfer.h"
#include "shaders/bench_arith_spv.h"
#include "shaders/bench_copy.h"
#include "shaders/bench_copy_spv.h"
#include "shaders/copy.h"

namespace facemote::bench {
namespace {

using vk::Buffer;
using vk::CommandBuffer;
using vk::Context;

constexpr std::uint32_t kTexelBytes = 16;

// A shape of bench_copy.comp: specialization constants 0 (workgroup), 1 (items per invocation)
// and 2 (the shape).
struct CopyShape {
  const char* name;
  std::uint32_t shape;
  std::uint32_t workgroup;
  std::uint32_t items;
};
constexpr CopyShape kShapes[] = {
    {"storage/strided/wg64/k1 (copy.comp)", shaders::kShapeStrided, 64, 1},
    {"storage/strided/wg64/k4", shaders::kShapeStrided, 64, 4},
    {"storage/strided/wg8/k1", shaders::kShapeStrided, 8, 1},
    {"storage/contiguous/wg64/k4", shaders::kShapeContiguous, 64, 4},
    {"storage/contiguous/wg8/k16", shaders::kShapeContiguous, 8, 16},
    {"storage/scalar/wg64/k1", shaders::kShapeScalar, 64, 1},
    {"storage/scalar/wg64/k4", shaders::kShapeScalar, 64, 4},
    {"texel/strided/wg64/k1", shaders::kShapeTexelStrided, 64, 1},
    {"texel/strided/wg64/k4", shaders::kShapeTexelStrided, 64, 4},
    {"texel/contiguous/wg8/k16", shaders::kShapeTexelContiguous, 8, 16},
};
constexpr const char* kCopyBufferName = "vkCmdCopyBuffer";

// The best device time of `repeats` submissions of what `record` records, in seconds.
double bestDeviceSeconds(const Context& context, int repeats,
                         const std::function<void(CommandBuffer&)>& record) {
  CommandBuffer commands(context);
  const vk::TimestampPool timestamps(context, 2);
  double best = INFINITY;
  for (int r = 0; r < std::max(repeats, 1); ++r) {
    commands.begin();
    commands.resetTimestamps(timestamps, 0, 2);
    commands.writeTimestamp(timestamps, 0);
    record(commands);
    commands.writeTimestamp(timestamps, 1);
    commands.end();
    commands.submitAndWait();
    best = std::min(best, timestamps.elapsedNs(0u, 1u) * 1e-9);
  }
  return best;
}

vk::Grid gridOf(const Context& context, std::uint64_t count, std::uint64_t perGroup) {
  const std::uint32_t groups = vk::groupCount(count, static_cast<std::uint32_t>(perGroup));
  return vk::gridFor(groups, context.info().maxWorkGroupCount);
}

// The source and destination of the copies, the source also as RGBA32UI texels.
struct CopyBuffers {
  CopyBuffers(const Context& context, std::size_t bytes)
      : src(context, bytes, vk::kStorageUsage | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT),
        dst(context, bytes),
        texels(context, src, VK_FORMAT_R32G32B32A32_UINT, kTexelBytes) {}
  Buffer src;
  Buffer dst;
  vk::BufferView texels;
};

// Zeroes dst, copies once with `record` and compares dst with `pattern`.
bool copiesExactly(const Context& context, CopyBuffers& b,
                   const std::vector<std::uint32_t>& pattern,
                   const std::function<void(CommandBuffer&)>& record) {
  vk::upload(context, b.dst,
             std::span<const std::uint32_t>(std::vector<std::uint32_t>(pattern.size())));
  vk::submitOnce(context, [&](CommandBuffer& commands) {
    record(commands);
    commands.computeToHost();
    commands.transferToHost();
  });
  std::vector<std::uint32_t> back(pattern.size());
  vk::download(context, b.dst, std::span<std::uint32_t>(back));
  return back == pattern;
}

Ceiling measureShape(const Context& context, CopyBuffers& b, const CopyShape& s,
                     const std::vector<std::uint32_t>& pattern, int repeats) {
  const vk::ComputePipeline pipeline(
      context,
      vk::KernelSpec{
          kBenchCopySpv, 2, s.workgroup, {s.items, s.shape}, sizeof(shaders::CopyPush), 1});
  vk::DescriptorSet set(context, pipeline.descriptorLayout());
  set.bind(0, b.src);
  set.bind(1, b.dst);
  set.bindTexels(2, b.texels);
  const std::size_t bytes = pattern.size() * sizeof(std::uint32_t);
  const std::size_t itemBytes = s.shape == shaders::kShapeScalar ? 4 : kTexelBytes;
  const auto count = static_cast<std::uint32_t>(bytes / itemBytes);
  const vk::Grid grid = gridOf(context, count, std::uint64_t{s.workgroup} * s.items);
  auto record = [&](CommandBuffer& c) {
    c.dispatch(pipeline, set, grid, shaders::CopyPush{count, 0, 0, 0});
  };
  if (!copiesExactly(context, b, pattern, record))
    throw std::runtime_error(std::string("copy shape ") + s.name + ": wrong result");
  return {s.name, 2.0 * static_cast<double>(bytes) / bestDeviceSeconds(context, repeats, record),
          true};
}

// bench_arith.comp's operations, and the same step on the host for the check.
struct ArithOp {
  const char* name;
  std::uint32_t op;
  float (*step)(float);
};
constexpr ArithOp kOps[] = {
    {"fma", shaders::kOpFma, [](float x) { return std::fma(x, 0.999f, 0.001f); }},
    {"pow", shaders::kOpPow, [](float x) { return std::pow(x, 0.999f); }},
    {"sin", shaders::kOpSin, [](float x) { return std::sin(x); }},
    {"exp2", shaders::kOpExp2, [](float x) { return std::exp2(-x); }},
};

// The host's result of item values `x` (one vec4): both chains, summed.
bool arithmeticMatches(const ArithOp& op, std::uint32_t steps, const float* in, const float* got) {
  const int swizzle[4] = {3, 2, 1, 0};
  for (int c = 0; c < 4; ++c) {
    float x = std::abs(in[c]) + 0.5f;
    float y = std::abs(in[swizzle[c]]) + 0.5f + 0.25f;
    for (std::uint32_t s = 0; s < steps; ++s) {
      x = op.step(x);
      y = op.step(y);
    }
    if (!(std::abs(got[c] - (x + y)) <= 1e-3f)) return false;  // also false for NaN
  }
  return true;
}

Ceiling measureOp(const Context& context, const ArithOp& op, Buffer& src, Buffer& dst,
                  const std::vector<float>& input, std::uint32_t steps, int repeats) {
  constexpr std::uint32_t kWorkgroup = 64;
  const vk::ComputePipeline pipeline(
      context,
      vk::KernelSpec{kBenchArithSpv, 2, kWorkgroup, {op.op, steps}, sizeof(shaders::CopyPush)});
  vk::DescriptorSet set(context, pipeline.descriptorLayout());
  set.bind(0, src);
  set.bind(1, dst);
  const auto items = static_cast<std::uint32_t>(input.size() / 4);
  const vk::Grid grid = gridOf(context, items, kWorkgroup);
  auto record = [&](CommandBuffer& c) {
    c.dispatch(pipeline, set, grid, shaders::CopyPush{items, 0, 0, 0});
  };
  vk::submitOnce(context, [&](CommandBuffer& c) {
    record(c);
    c.computeToHost();
  });
  std::vector<float> back(input.size());
  vk::download(context, dst, std::span<float>(back));
  for (std::size_t i = 0; i < items; ++i) {
    if (!arithmeticMatches(op, steps, &input[4 * i], &back[4 * i]))
      throw std::runtime_error(std::string("arithmetic ") + op.name + ": wrong result at item " +
                               std::to_string(i));
  }
  const double operations = 8.0 * steps * items;  // two vec4 chains a step
  return {op.name, operations / bestDeviceSeconds(context, repeats, record), true};
}

}  // namespace

std::size_t copyBytesLimit(const Context& context) {
  const vk::DeviceInfo& info = context.info();
  std::uint64_t limit = std::min<std::uint64_t>(info.maxStorageBufferRange,
                                                std::uint64_t{info.maxTexelBufferElements} * 16);
  limit = std::min<std::uint64_t>(limit, info.maxMemoryAllocationSize);
  return static_cast<std::size_t>(limit - limit % 256);
}

std::vector<Ceiling> measureCopies(const Context& context, std::size_t bytes, int repeats) {
  if (bytes == 0 || bytes % 256 != 0 || bytes > copyBytesLimit(context))
    throw std::invalid_argument("copy size " + std::to_string(bytes) +
                                ": a multiple of 256 bytes up to " +
                                std::to_string(copyBytesLimit(context)));
  CopyBuffers buffers(context, bytes);
  std::vector<std::uint32_t> pattern(bytes / sizeof(std::uint32_t));
  std::mt19937 rng(static_cast<std::uint32_t>(bytes));
  std::generate(pattern.begin(), pattern.end(), rng);
  vk::upload(context, buffers.src, std::span<const std::uint32_t>(pattern));
  std::vector<Ceiling> out;
  auto copyBuffer = [&](CommandBuffer& c) { c.copy(buffers.src, buffers.dst, bytes); };
  if (!copiesExactly(context, buffers, pattern, copyBuffer))
    throw std::runtime_error(std::string(kCopyBufferName) + ": wrong result");
  out.push_back({kCopyBufferName,
                 2.0 * static_cast<double>(bytes) / bestDeviceSeconds(context, repeats, copyBuffer),
                 false});
  for (const CopyShape& s : kShapes)
    out.push_back(measureShape(context, buffers, s, pattern, repeats));
  return out;
}

Ceiling bestShaderCopy(const std::vector<Ceiling>& copies) {
  Ceiling best{"none", 0, true};
  for (const Ceiling& c : copies)
    if (c.shader && c.rate > best.rate) best = c;
  return best;
}

Ceiling copyBufferRate(const std::vector<Ceiling>& copies) {
  for (const Ceiling& c : copies)
    if (c.name == kCopyBufferName) return c;
  return {kCopyBufferName, 0, false};
}

double memcpyRate(std::size_t bytes, int repeats) {
  std::vector<char> a(bytes, 1), b(bytes, 0);
  std::memcpy(b.data(), a.data(), bytes);  // first touch of b's pages, untimed
  double best = INFINITY;
  for (int i = 0; i < std::max(repeats, 1); ++i) {
    const auto start = std::chrono::steady_clock::now();
    std::memcpy(b.data(), a.data(), bytes);
    asm volatile("" : : "r"(b.data()) : "memory");  // keep the copy
    best = std::min(
        best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return 2.0 * static_cast<double>(bytes) / best;
}

std::vector<Ceiling> measureArithmetic(const Context& context, std::uint32_t items,
                                       std::uint32_t steps, int repeats) {
  std::vector<float> input(std::size_t{items} * 4);
  std::mt19937 rng(items);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::generate(input.begin(), input.end(), [&] { return unit(rng); });
  Buffer src(context, input.size() * sizeof(float)), dst(context, input.size() * sizeof(float));
  vk::upload(context, src, std::span<const float>(input));
  std::vector<Ceiling> out;
  for (const ArithOp& op : kOps)
    out.push_back(measureOp(context, op, src, dst, input, steps, repeats));
  return out;
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  double one = 0, five = 0, fifteen = 0;
  if (!(in >> one >> five >> fifteen)) return "load unknown";
  char text[64];
  std::snprintf(text, sizeof text, "load %.2f %.2f %.2f", one, five, fifteen);
  return text;
}

}  // namespace facemote::bench
