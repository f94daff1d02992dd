#pragma once
// A VkPipelineCache kept in a file between processes, so that a later run on the same device,
// driver and shaders creates its pipelines from the driver's cached work (docs/vulkan.md,
// "Pipeline cache"). A missing, corrupt, truncated, foreign or unreadable file is ignored with a
// note: the cache only ever saves time, it never fails a run.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <volk.h>

#include "host/vk/context.h"
#include "host/vk/handle.h"

namespace facemote::vk {

// Files larger than this are not read (and data larger than this is not written): a few
// pipelines' cache is kilobytes to a few megabytes on any driver.
inline constexpr std::uint64_t kMaxPipelineCacheBytes = 64u << 20;

// Where a pipeline cache lives and who hears about it.
struct PipelineCacheOptions {
  std::filesystem::path directory;                    // empty: in memory only, no file
  std::function<void(const std::string&)> note = {};  // what was read, written or ignored, and why
};

// 64-bit FNV-1a of `bytes`, continuing from `seed` (its offset basis to start): the content key
// of embedded SPIR-V, and the check of a cache file's bytes.
inline constexpr std::uint64_t kHashSeed = 0xcbf29ce484222325ull;
std::uint64_t hashBytes(std::span<const std::byte> bytes, std::uint64_t seed = kHashSeed);

// Owns one VkPipelineCache, seeded from the file for this device and `contentKey` (a hash of the
// SPIR-V its pipelines are made from), and written back when destroyed if the driver's data
// changed. Neither copyable nor movable; the Context must outlive it.
class PipelineCache {
 public:
  PipelineCache(const Context& context, std::uint64_t contentKey, PipelineCacheOptions options);
  ~PipelineCache();
  PipelineCache(const PipelineCache&) = delete;
  PipelineCache& operator=(const PipelineCache&) = delete;

  VkPipelineCache handle() const { return cache_.get(); }
  // DIR/pipelines-KEY.bin, KEY a hash of the device (vendor, device, pipelineCacheUUID), the
  // driver version and the content key; empty without a directory.
  const std::filesystem::path& file() const { return file_; }
  // Whether the driver was given data read from file().
  bool loadedFromFile() const { return !loaded_.empty(); }
  // Writes the driver's data to file() (a temporary renamed over it, never through a link) when
  // it differs from what was read. Never throws: a failure is a note.
  void save() noexcept;

 private:
  std::vector<std::byte> readValidFile() const;
  void writeFile(std::span<const std::byte> data) const;
  void tell(const std::string& text) const;

  const Context* context_;
  PipelineCacheOptions options_;
  std::uint64_t key_ = 0;
  std::filesystem::path file_;
  std::vector<std::byte> loaded_;  // the driver data read from file_, empty if none
  Owned<VkPipelineCache> cache_;
};

}  // namespace facemote::vk
