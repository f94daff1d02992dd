#include "host/output_assembly.h"

#include <algorithm>
#include <chrono>
#include <string>

#include "core_cpu/error.h"
#include "core_cpu/ordered_ahead.h"
#include "host/stopwatch.h"

namespace facemote::vk {
namespace {

// Whole jobs are unpacked ahead in blocks of this many: one job of a short clip takes a few
// microseconds, about what handing it between threads costs.
constexpr std::size_t kBlockJobs = 32;
// Whole jobs in a row are unpacked ahead only from this many on: fewer do not pay for the
// threads' start.
constexpr std::size_t kAheadFrom = 2 * kBlockJobs;

}  // namespace

Clip& OutputAssembly::Output::of(std::span<const Clip> clips, std::uint32_t c) {
  if (!clip || input != c) {
    clip.emplace(clips[c]);
    input = c;
  }
  return *clip;
}

OutputAssembly::OutputAssembly(std::span<const Clip> clips, std::span<const Job> jobs,
                               std::span<const ClipMasks> masks, DataLayout layout,
                               unsigned threads)
    : clips_(clips),
      jobs_(jobs),
      masks_(masks),
      layout_(layout),
      threads_(threads),
      ahead_(threads > 1 ? 2 * std::size_t{threads} : 0,
             Block{std::vector<Output>(kBlockJobs), 0, nullptr}) {}

double OutputAssembly::deliver(const Chunk& chunk, std::span<const float> outputs,
                               const JobSink& sink) {
  double ns = 0;
  const std::span<const JobPart> parts = chunk.parts;
  for (std::size_t p = 0; p < parts.size();) {
    std::size_t end = p;
    while (end < parts.size() && aheadable(parts[end])) ++end;
    if (end - p >= kAheadFrom) {
      ns += deliverAhead(parts.subspan(p, end - p), outputs, sink);
      p = end;
      continue;
    }
    for (end = std::max(end, p + 1); p < end; ++p) {  // too few to hand out, or one that cannot be
      const auto start = std::chrono::steady_clock::now();
      unpack(parts[p], outputs, held_, threads_);
      ns += nsSince(start);
      if (parts[p].lastOfJob) sink(parts[p].job, *held_.clip);
    }
  }
  return ns;
}

// A whole job of a short clip: its part is its only one, and readPart would not split it.
bool OutputAssembly::aheadable(const JobPart& part) const {
  return !ahead_.empty() && part.firstChannel == 0 && part.channels == gpu::kChannels &&
         part.lastOfJob && clips_[jobs_[part.job].clip].frames < kParallelUnpackFrames;
}

double OutputAssembly::deliverAhead(std::span<const JobPart> parts, std::span<const float> outputs,
                                    const JobSink& sink) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t blocks = (parts.size() + kBlockJobs - 1) / kBlockJobs;
  const auto blockParts = [&](std::size_t b) {
    return parts.subspan(b * kBlockJobs, std::min(kBlockJobs, parts.size() - b * kBlockJobs));
  };
  double sinkNs = 0;  // added by one deliverer at a time, read once the workers are joined
  OrderedAhead<Block>(
      blocks, ahead_, threads_,
      [&](std::size_t b, Block& block) {
        const std::span<const JobPart> todo = blockParts(b);
        block.error = nullptr;
        try {
          for (block.unpacked = 0; block.unpacked < todo.size(); ++block.unpacked) {
            unpack(todo[block.unpacked], outputs, block.outputs[block.unpacked], 1);
          }
        } catch (...) {
          block.error = std::current_exception();
        }
      },
      [&](std::size_t b, Block& block) {
        const auto sinkStart = std::chrono::steady_clock::now();
        const std::span<const JobPart> done = blockParts(b).first(block.unpacked);
        for (std::size_t i = 0; i < done.size(); ++i) sink(done[i].job, *block.outputs[i].clip);
        sinkNs += nsSince(sinkStart);
        if (block.error) std::rethrow_exception(block.error);
      })
      .wait();
  return nsSince(start) - sinkNs;
}

void OutputAssembly::unpack(const JobPart& part, std::span<const float> outputs, Output& out,
                            unsigned threads) const {
  const std::uint32_t clip = jobs_[part.job].clip;
  try {
    readPart(part, layout_, outputs, masks_[clip], out.of(clips_, clip), threads);
  } catch (const InputError& e) {  // what validateJobs cannot see: name the job
    throw InputError("job " + std::to_string(part.job) + " (clip " + std::to_string(clip) +
                     "): " + e.what());
  }
}

}  // namespace facemote::vk
