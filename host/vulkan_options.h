#pragma once
// The Vulkan backend's options and what it reports: with vulkan_backend.h, all that callers
// (cli/, bench/, other projects) see of host/; the engine's internals stay behind the backend.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "host/vk/context.h"
#include "host/vk/fault_injection.h"

namespace facemote::vk {

// How a part's samples lie in the buffers. kChannel: each channel's frames contiguous
// (chStride = frames, frameStride = 1), for one invocation streaming a channel on CPU devices.
// kInterleaved: a frame's channels contiguous (chStride = 1, frameStride = channels), so that
// neighbouring invocations read neighbouring addresses on GPUs. kAuto picks by device.
enum class DataLayout { kAuto, kChannel, kInterleaved };

// "auto", "channel" or "interleaved".
const char* layoutName(DataLayout layout);
// The layout layoutName gives `name`; empty for any other text.
std::optional<DataLayout> layoutFromName(std::string_view name);

// How the backend runs. The defaults suit every device; tests force the rest.
struct VulkanOptions {
  ContextOptions context;                 // validation and `--device N`
  DataLayout layout = DataLayout::kAuto;  // auto: kChannel on CPU devices, else kInterleaved
  bool forceStaging = false;              // staging copies even where buffers are mapped
  // Per binding kind, over all chunks in flight (each set of buffers gets its share), below the
  // device's own limits.
  std::uint64_t maxChunkBytes = 32u << 20;
  std::uint32_t maxPartsPerChunk = 16384;  // job parts (x 51 invocations), over all in flight
  // Chunks submitted before the oldest is waited for, each in its own set of buffers: the host
  // packs and unpacks one while the device runs another (1: one at a time). 0: 2, but 1 on CPU
  // devices for long clips (chunksInFlightFor in host/chunk_buffers.h says why).
  std::uint32_t chunksInFlight = 0;
  // 0: the subgroup size on CPU devices (lavapipe runs each workgroup on one thread, so small
  // groups spread a chunk's few channels over its threads: docs/performance.md), else 64.
  std::uint32_t workgroupSize = 0;
  bool profile = false;  // per-stage GPU timestamps and host times, into VulkanBackend::profile()
  // Caps each dispatch's frame window (0: only lavapipe's loop budget does; test-only: many
  // windows on short clips).
  std::uint32_t maxWindowFrames = 0;
  // Threads that unpack outputs: whole jobs of short clips ahead, a long clip by frames
  // (docs/vulkan.md); 0: the hardware's, at most 8.
  unsigned hostThreads = 0;
  // Test-only failures of the Context the backend makes (host/vk/fault_injection.h).
  FaultInjection faults;
  // Where the pipeline cache is kept between processes (host/vk/pipeline_cache.h); empty: none
  // (the CLI's default is $XDG_CACHE_HOME/facemote, cli/backend_choice.h).
  std::filesystem::path pipelineCacheDirectory;
  // Hears what the pipeline cache read, wrote or ignored and each pipeline created (--verbose);
  // empty: silent.
  std::function<void(const std::string&)> notice;
};

// Parses FACEMOTE_INJECT_FAULT, the CLI's testing hook: comma-separated
// `allocations-fail-from:BYTES`, `device-lost-at-submission:N` and `pipelines-fail-from:N`, each
// number at least 1; empty text injects nothing. Throws InputError naming the text otherwise.
FaultInjection parseFaultInjection(std::string_view text);

// The modifier's passes in the order they run; a profile's GPU times are indexed by them.
enum class PassKind { kFused, kModulate, kAnalyze, kFree, kQuick, kSustain, kClamp };
inline constexpr int kPassKinds = 7;
// "fused", "modulate", "analyze", "free", "quick", "sustain", "clamp".
const char* passName(int pass);

// Where a profiled backend's time went, summed over the runs since the last resetProfile().
struct StageProfile {
  std::array<double, kPassKinds> gpuNs{};  // per pass kind (passName), all chunks
  double packNs = 0;  // host: writing inputs and JobDescs into the mapped buffers
  // Host time in vkQueueSubmit (a driver that runs the work inside the call blocks there) and
  // blocked in fence waits: together, the device's time the host's own work did not hide.
  double submitNs = 0;
  double waitNs = 0;
  double unpackNs = 0;  // host: reading outputs back into clips (the sink excluded)
  std::uint64_t chunks = 0;
  // GPU time of all passes. gpuTotalNs() - submitNs - waitNs is the host's work done while the
  // device ran (about minus the submission overhead with one chunk in flight).
  double gpuTotalNs() const;
};

}  // namespace facemote::vk
