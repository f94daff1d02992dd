// The streaming-copy kernel's bandwidth: the ceiling every modifier stage is compared against.
//
//   copy/<variant>/Bytes[n]/gpu_timestamps  device time between timestamps around the dispatches
//   copy/<variant>/Bytes[n]/submit_wait     host wall time from vkQueueSubmit to the fence wait
//   copy/memcpy/Bytes[n]                    the CPU baseline, measured in the same run
//
// bytes_per_second counts bytes read + written (2n per copy); vs_memcpy is that rate over the
// memcpy rate of the same size. Buffers larger than maxStorageBufferRange are copied in windows,
// one descriptor set and dispatch per window, as the modifier kernels will have to.
// Options: --device N, plus every --benchmark_* flag.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "host/copy_kernel.h"
#include "host/vk/buffer.h"
#include "host/vk/command.h"
#include "host/vk/context.h"
#include "host/vk/timestamp.h"
#include "host/vk/transfer.h"

namespace facemote::bench {
namespace {

using vk::Buffer;
using vk::CommandBuffer;
using vk::Context;
using vk::CopyKernel;
using vk::DescriptorSet;

constexpr std::size_t kMiB = 1024 * 1024;
constexpr std::size_t kSizes[] = {16 * kMiB, 64 * kMiB, 256 * kMiB};

// A kernel shape: workgroup size and items per invocation (specialization constants 0 and 1).
struct Variant {
  const char* name;
  std::uint32_t workgroup;
  std::uint32_t itemsPerInvocation;
};
constexpr Variant kVariants[] = {{"storage", 64, 1}, {"storage_unroll4", 64, 4}};

// src -> dst copy of `bytes`, split into windows no larger than maxStorageBufferRange.
class WindowedCopy {
 public:
  WindowedCopy(const Context& context, const CopyKernel& kernel, const Buffer& src,
               const Buffer& dst, std::size_t bytes)
      : kernel_(kernel) {
    const vk::DeviceInfo& info = context.info();
    VkDeviceSize window = std::min<VkDeviceSize>(info.maxStorageBufferRange, bytes);
    window -= window % std::max<VkDeviceSize>(info.minStorageBufferOffsetAlignment, 16);
    for (VkDeviceSize offset = 0; offset < bytes; offset += window) {
      const VkDeviceSize length = std::min<VkDeviceSize>(window, bytes - offset);
      sets_.push_back(kernel.bind(src, dst, offset, offset, length));
      counts_.push_back(static_cast<std::uint32_t>(length / shaders::kCopyElementBytes));
    }
  }

  void record(CommandBuffer& commands) const {
    for (std::size_t i = 0; i < sets_.size(); ++i) {
      kernel_.record(commands, sets_[i], shaders::CopyPush{counts_[i], 0, 0, 0});
    }
  }

 private:
  const CopyKernel& kernel_;
  std::vector<DescriptorSet> sets_;
  std::vector<std::uint32_t> counts_;
};

// The source and destination of one size, shared by every variant.
struct BufferPair {
  BufferPair(const Context& context, std::size_t bytes)
      : src(context, bytes), dst(context, bytes) {}
  Buffer src;
  Buffer dst;
};

// Everything one benchmark needs, made once.
struct CopySetup {
  CopySetup(const Context& context, const CopyKernel& kernel, std::shared_ptr<BufferPair> pair,
            std::size_t bytes)
      : buffers(std::move(pair)), copy(context, kernel, buffers->src, buffers->dst, bytes) {}
  std::shared_ptr<BufferPair> buffers;
  WindowedCopy copy;
};

double memcpyBytesPerSecond(std::size_t bytes) {
  std::vector<char> a(bytes, 1), b(bytes, 0);
  double best = 0.0;
  for (int i = 0; i < 5; ++i) {
    const auto start = std::chrono::steady_clock::now();
    std::memcpy(b.data(), a.data(), bytes);
    benchmark::DoNotOptimize(b.data());
    const std::chrono::duration<double> s = std::chrono::steady_clock::now() - start;
    best = std::max(best, 2.0 * static_cast<double>(bytes) / s.count());
  }
  return best;
}

// Fills src with a seeded pattern, copies once and compares every byte; false on a mismatch.
bool checkOnce(const Context& context, CopySetup& setup, std::size_t bytes) {
  std::vector<std::uint32_t> pattern(bytes / sizeof(std::uint32_t));
  std::mt19937 rng(static_cast<std::uint32_t>(bytes));
  std::generate(pattern.begin(), pattern.end(), rng);
  vk::upload(context, setup.buffers->src, std::span<const std::uint32_t>(pattern));
  vk::submitOnce(context, [&](CommandBuffer& commands) {
    setup.copy.record(commands);
    commands.computeToHost();
  });
  std::vector<std::uint32_t> back(pattern.size());
  vk::download(context, setup.buffers->dst, std::span<std::uint32_t>(back));
  return back == pattern;
}

// One timed copy: records timestamps around the windows, submits, waits; returns seconds.
double timedCopy(const CopySetup& setup, CommandBuffer& commands,
                 const vk::TimestampPool& timestamps, bool gpuTime) {
  commands.begin();
  commands.resetTimestamps(timestamps, 0, 2);
  commands.writeTimestamp(timestamps, 0);
  setup.copy.record(commands);
  commands.writeTimestamp(timestamps, 1);
  commands.end();
  const auto start = std::chrono::steady_clock::now();
  commands.submitAndWait();
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
  return gpuTime ? timestamps.elapsedNs(0u, 1u) * 1e-9 : wall.count();
}

void registerCopy(const Context& context, const Variant& variant, std::size_t bytes,
                  std::shared_ptr<CopySetup> setup, double memcpyRate) {
  for (bool gpuTime : {true, false}) {
    const std::string name = std::string("copy/") + variant.name + "/Bytes[" +
                             std::to_string(bytes) + "]/" +
                             (gpuTime ? "gpu_timestamps" : "submit_wait");
    benchmark::RegisterBenchmark(
        name.c_str(),
        [&context, setup, bytes, gpuTime, memcpyRate](benchmark::State& state) {
          CommandBuffer commands(context);
          vk::TimestampPool timestamps(context, 2);
          double seconds = 0.0;
          for (auto _ : state) {
            const double s = timedCopy(*setup, commands, timestamps, gpuTime);
            state.SetIterationTime(s);
            seconds += s;
          }
          const double rate = 2.0 * static_cast<double>(bytes) * state.iterations() / seconds;
          state.SetBytesProcessed(static_cast<std::int64_t>(2 * bytes * state.iterations()));
          state.counters["vs_memcpy"] = rate / memcpyRate;
        })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  }
}

void registerMemcpy(std::size_t bytes) {
  const std::string name = "copy/memcpy/Bytes[" + std::to_string(bytes) + "]";
  benchmark::RegisterBenchmark(name.c_str(), [bytes](benchmark::State& state) {
    std::vector<char> a(bytes, 1), b(bytes, 0);
    for (auto _ : state) {
      std::memcpy(b.data(), a.data(), bytes);
      benchmark::DoNotOptimize(b.data());
      benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(2 * bytes * state.iterations()));
  })->Unit(benchmark::kMillisecond);
}

std::optional<std::uint32_t> takeDeviceFlag(int& argc, char** argv) {
  std::optional<std::uint32_t> device;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--device") == 0) {
      device = static_cast<std::uint32_t>(std::stoul(argv[i + 1]));
      std::copy(argv + i + 2, argv + argc, argv + i);
      argc -= 2;
      break;
    }
  }
  return device;
}

}  // namespace
}  // namespace facemote::bench

int main(int argc, char** argv) {
  using namespace facemote::bench;
  try {
    const Context context(facemote::vk::ContextOptions{false, takeDeviceFlag(argc, argv), {}});
    benchmark::Initialize(&argc, argv);
    const facemote::vk::DeviceInfo& info = context.info();
    std::printf("device [%u] %s, driver %s %s\n", info.index, info.name.c_str(),
                info.driverName.c_str(), info.driverInfo.c_str());
    std::vector<std::unique_ptr<CopyKernel>> kernels;
    for (const Variant& v : kVariants) {
      kernels.push_back(std::make_unique<CopyKernel>(context, v.workgroup, v.itemsPerInvocation));
    }
    for (std::size_t bytes : kSizes) {
      const double memcpyRate = memcpyBytesPerSecond(bytes);
      registerMemcpy(bytes);
      auto pair = std::make_shared<BufferPair>(context, bytes);
      for (std::size_t v = 0; v < kernels.size(); ++v) {
        auto setup = std::make_shared<CopySetup>(context, *kernels[v], pair, bytes);
        if (!checkOnce(context, *setup, bytes)) {
          std::fprintf(stderr, "copy/%s/Bytes[%zu]: wrong result; not timing it\n",
                       kVariants[v].name, bytes);
          return 1;
        }
        registerCopy(context, kVariants[v], bytes, setup, memcpyRate);
      }
    }
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facemote_bench_copy: %s\n", e.what());
    return 1;
  }
  return 0;
}
