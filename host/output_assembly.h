#pragma once
// A finished chunk's outputs as the jobs' output clips, handed to the sink in job order, one call
// at a time. Whole jobs of short clips are unpacked ahead on `threads` threads, which also
// deliver them (OrderedAhead); long clips split their frames over the threads instead
// (readPart), on a CPU device while it is idle (one chunk in flight for long clips).
#include <cstdint>
#include <exception>
#include <optional>
#include <span>
#include <vector>

#include "core_cpu/batch.h"
#include "core_cpu/clip.h"
#include "host/batch_planner.h"
#include "host/chunk_io.h"
#include "host/vulkan_options.h"

namespace facemote::vk {

class OutputAssembly {
 public:
  // `clips`, `jobs` and `masks` (channelMasks(clips)) outlive it.
  OutputAssembly(std::span<const Clip> clips, std::span<const Job> jobs,
                 std::span<const ClipMasks> masks, DataLayout layout, unsigned threads);

  // Unpacks every part of `chunk` from `outputs` and hands each job whose last part it holds to
  // `sink`, in order. Returns the nanoseconds it spent other than in `sink`. Throws InputError
  // naming the job, frame and FAP of an output that is not finite, after the jobs before it.
  double deliver(const Chunk& chunk, std::span<const float> outputs, const JobSink& sink);

 private:
  // An output being assembled: a copy of its job's clip. Every job rewrites all 51 affected
  // channels and nothing else differs between jobs of one clip, so a later job of the same clip
  // reuses it.
  struct Output {
    std::optional<Clip> clip;
    std::uint32_t input = 0;  // the batch clip it copies
    Clip& of(std::span<const Clip> clips, std::uint32_t c);
  };

  double deliverAhead(std::span<const JobPart> parts, std::span<const float> outputs,
                      const JobSink& sink);
  void unpack(const JobPart& part, std::span<const float> outputs, Output& out,
              unsigned threads) const;
  bool aheadable(const JobPart& part) const;

  std::span<const Clip> clips_;
  std::span<const Job> jobs_;
  std::span<const ClipMasks> masks_;
  DataLayout layout_;
  unsigned threads_;
  // A job split across chunks (the plan orders jobs by clip and a job's parts in order, and
  // chunks are delivered in order) is held here until its last part.
  Output held_;
  // Consecutive whole jobs, unpacked on one thread: the first `unpacked`, then `error` if one
  // failed (the jobs before it are still delivered).
  struct Block {
    std::vector<Output> outputs;
    std::size_t unpacked = 0;
    std::exception_ptr error;
  };
  std::vector<Block> ahead_;  // the slots blocks are unpacked into
};

}  // namespace facemote::vk
