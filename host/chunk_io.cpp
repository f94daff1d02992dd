#include "host/chunk_io.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>

#include "core_cpu/error.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/frame_mask.h"
#include "core_cpu/parallel_items.h"
#include "host/modifier_model.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif

namespace facemote::vk {
namespace {

// Strides of a part of `channels` channels over `frames` frames (rows padded to whole quads).
struct Strides {
  std::uint64_t channel;
  std::uint64_t frame;
};

Strides stridesOf(DataLayout layout, std::uint64_t frames, std::uint32_t channels) {
  return layout == DataLayout::kInterleaved ? Strides{1, channels}
                                            : Strides{paddedFrames(frames), 1};
}

// Frames a block: its rows of a clip (68 FAPs each) stay in cache while each channel reads or
// writes its column, instead of every channel walking the whole clip (docs/performance.md).
constexpr int kBlock = 256;

}  // namespace

void writeInputs(const Chunk& chunk, std::span<const Clip> clips, DataLayout layout,
                 std::span<float> inputs) {
  for (const InputSlice& slice : chunk.inputs) {
    const Clip& clip = clips[slice.clip];
    const auto frames = static_cast<std::uint64_t>(clip.frames);
    const Strides s = stridesOf(layout, frames, slice.channels);
    for (int block = 0; block < clip.frames; block += kBlock) {
      const int blockEnd = std::min(clip.frames, block + kBlock);
      for (std::uint32_t l = 0; l < slice.channels; ++l) {
        const int fap = channelFaps()[slice.firstChannel + l];
        float* base = inputs.data() + slice.offset + l * s.channel;
        for (int f = block; f < blockEnd; ++f) base[f * s.frame] = clip.value(f, fap);
      }
    }
    for (std::uint32_t l = 0; l < slice.channels; ++l) {
      float* base = inputs.data() + slice.offset + l * s.channel;
      // The padding to a whole quad, which the streaming passes read.
      for (std::uint64_t f = frames; f < paddedFrames(frames); ++f) base[f * s.frame] = 0.0f;
    }
  }
}

void describeParts(const Chunk& chunk, std::span<const Clip> clips, std::span<const Job> jobs,
                   const Model& model, DataLayout layout, std::vector<gpu::JobDesc>& descs) {
  descs.resize(chunk.parts.size());
  for (std::size_t p = 0; p < chunk.parts.size(); ++p) {
    const JobPart& part = chunk.parts[p];
    const Job& job = jobs[part.job];
    const Clip& clip = clips[job.clip];
    gpu::JobDesc d = describeJob(job.effort, clip.fps, model.tables.constants);
    const Strides s = stridesOf(layout, static_cast<std::uint64_t>(clip.frames), part.channels);
    d.inBase = static_cast<gpu::uint>(chunk.inputs[part.input].offset);
    d.outBase = static_cast<gpu::uint>(part.offset);
    d.frames = static_cast<gpu::uint>(clip.frames);
    d.statsBase = static_cast<gpu::uint>(p * gpu::kChannels);
    d.firstChannel = part.firstChannel;
    d.channels = part.channels;
    d.chStride = static_cast<gpu::uint>(s.channel);
    d.frameStride = static_cast<gpu::uint>(s.frame);
    descs[p] = d;
  }
}

namespace {

// Frame by frame, each clip row once (a clip is frame-major: a channel at a time would walk the
// whole clip 51 times), the range of every column in one pass over the rows; the channels' are
// picked at the end.
ClipRanges rangesOf(const Clip& clip) {
  std::array<float, kFapCount> lo{};
  std::array<float, kFapCount> hi{};
  if (clip.frames > 0) std::copy_n(&clip.values[Clip::index(0, 1)], kFapCount, lo.begin());
  hi = lo;
  for (int f = 1; f < clip.frames; ++f) {
    const float* row = &clip.values[Clip::index(f, 1)];
    for (int k = 0; k < kFapCount; ++k) {
      lo[k] = std::min(lo[k], row[k]);
      hi[k] = std::max(hi[k], row[k]);
    }
  }
  ClipRanges r;
  for (std::size_t c = 0; c < gpu::kChannels; ++c) {
    const int k = channelFaps()[c] - 1;
    r[c] = {0.0f, lo[k], hi[k], 0.0f};
  }
  return r;
}

// Frame by frame too, the mask a word at a time: how many frames mask each of FAPs 1 to 64 in
// (the channels' FAPs are 3 to 60), and whether any value of a FAP is not 0.
ClipMasks masksOf(const Clip& clip) {
  std::array<int, 64> in{};
  std::array<std::uint8_t, kFapCount> nonzero{};
  for (int f = 0; f < clip.frames; ++f) {
    const std::uint64_t low = frameMask(clip, f).low;
    const float* row = &clip.values[Clip::index(f, 1)];
    for (int k = 0; k < 64; ++k) in[k] += static_cast<int>((low >> k) & 1u);
    for (int k = 0; k < kFapCount; ++k) nonzero[k] |= row[k] != 0.0f ? 1 : 0;
  }
  ClipMasks masks;
  for (std::size_t c = 0; c < gpu::kChannels; ++c) {
    const int k = channelFaps()[c] - 1;
    if (k >= 64) throw std::logic_error("a channel's FAP above 64");
    // holdMaskedOut leaves a channel never masked in at 0
    masks[c] = in[k] == clip.frames            ? ChannelMask::kAll
               : in[k] == 0 && nonzero[k] == 0 ? ChannelMask::kNone
                                               : ChannelMask::kMixed;
  }
  return masks;
}

}  // namespace

std::vector<ClipRanges> inputRanges(std::span<const Clip> clips, unsigned threads) {
  std::vector<ClipRanges> ranges(clips.size());
  forEachItem(clips.size(), threads, [&](std::size_t c) { ranges[c] = rangesOf(clips[c]); });
  return ranges;
}

void writeStats(const Chunk& chunk, std::span<const Job> jobs, std::span<const ClipRanges> ranges,
                std::span<gpu::ChannelStats> stats) {
  for (std::size_t p = 0; p < chunk.parts.size(); ++p) {
    const JobPart& part = chunk.parts[p];
    const ClipRanges& r = ranges[jobs[part.job].clip];
    std::copy_n(r.begin() + part.firstChannel, part.channels, stats.begin() + p * gpu::kChannels);
  }
}

std::vector<ClipMasks> channelMasks(std::span<const Clip> clips, unsigned threads,
                                    Holding holding) {
  if (holding == Holding::kNone) {
    ClipMasks all;
    all.fill(ChannelMask::kAll);
    return std::vector<ClipMasks>(clips.size(), all);
  }
  std::vector<ClipMasks> masks(clips.size());
  forEachItem(clips.size(), threads, [&](std::size_t c) { masks[c] = masksOf(clips[c]); });
  return masks;
}

namespace {

[[noreturn]] void throwNotFinite(int frame, int fap) {
  throw InputError("frame " + std::to_string(frame) + ", " + std::string(fapInfo(fap).name) +
                   ": modified value does not fit a float");
}

// Frames [begin, end) of a channel every frame of which is masked in: a plain copy, with the
// finiteness test folded in branch-free (the frame is looked for only when one fails).
void copyColumn(const float* base, std::uint64_t stride, int begin, int end, int fap, Clip& out) {
  constexpr std::uint32_t kExponent = 0x7f800000u;  // all ones: an infinity or a NaN
  std::uint32_t special = 0;
  for (int f = begin; f < end; ++f) {
    const float v = base[f * stride];
    special |= (std::bit_cast<std::uint32_t>(v) & kExponent) == kExponent ? 1u : 0u;
    out.value(f, fap) = v;
  }
  if (special == 0) return;
  for (int f = begin; f < end; ++f) {
    if (!std::isfinite(base[f * stride])) throwNotFinite(f, fap);
  }
}

#if defined(__SSE2__)
// Whether any of the four values is an infinity or a NaN (its exponent all ones), as lanes.
inline __m128i specialLanes(__m128 v) {
  const __m128i exponent = _mm_set1_epi32(0x7f800000);
  return _mm_cmpeq_epi32(_mm_and_si128(_mm_castps_si128(v), exponent), exponent);
}
#endif

// copyColumn of four channel-contiguous channels at once whose FAPs are consecutive, `fap` the
// first: four frames of the four at a time, transposed in registers and stored as a piece of
// each frame's row (the column-at-a-time copy stored each value to its own row: 17% of W2's NumPy
// run on Vulkan). A non-finite value is looked for, and named, channel by channel as copyColumn
// does.
void copyFourColumns(const float* base, std::uint64_t channelStride, int begin, int end, int fap,
                     Clip& out) {
  const float* in[4] = {base, base + channelStride, base + 2 * channelStride,
                        base + 3 * channelStride};
  float* row = &out.values[Clip::index(begin, fap)];
  int f = begin;
  bool special = false;
#if defined(__SSE2__)
  __m128i lanes = _mm_setzero_si128();
  for (; f + 4 <= end; f += 4, row += 4 * kFapCount) {
    __m128 r0 = _mm_loadu_ps(in[0] + f), r1 = _mm_loadu_ps(in[1] + f);
    __m128 r2 = _mm_loadu_ps(in[2] + f), r3 = _mm_loadu_ps(in[3] + f);
    lanes = _mm_or_si128(_mm_or_si128(lanes, _mm_or_si128(specialLanes(r0), specialLanes(r1))),
                         _mm_or_si128(specialLanes(r2), specialLanes(r3)));
    _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
    _mm_storeu_ps(row, r0);
    _mm_storeu_ps(row + kFapCount, r1);
    _mm_storeu_ps(row + 2 * kFapCount, r2);
    _mm_storeu_ps(row + 3 * kFapCount, r3);
  }
  special = _mm_movemask_epi8(lanes) != 0;
#endif
  for (; f < end; ++f, row += kFapCount) {
    for (int k = 0; k < 4; ++k) {
      row[k] = in[k][f];
      special = special || !std::isfinite(row[k]);
    }
  }
  if (!special) return;
  for (int k = 0; k < 4; ++k) copyColumn(in[k], 1, begin, end, fap + k, out);  // throws
}

// The same for a channel masked in on some frames: the others hold the last masked-in output.
float holdColumn(const float* base, std::uint64_t stride, int begin, int end, int fap, float held,
                 Clip& out) {
  for (int f = begin; f < end; ++f) {
    const float v = base[f * stride];
    if (!std::isfinite(v)) throwNotFinite(f, fap);
    if (out.masked(f, fap)) held = v;
    out.value(f, fap) = held;
  }
  return held;
}

// Whether the part's channels l to l + 3 are all masked in on every frame and stand for four
// consecutive FAPs (so a frame's four values are one piece of its row).
bool fourCopiedTogether(const JobPart& part, const ClipMasks& masks, std::uint32_t l) {
  if (l + 4 > part.channels) return false;
  const std::uint32_t c = part.firstChannel + l;
  for (std::uint32_t k = 0; k < 4; ++k) {
    if (masks[c + k] != ChannelMask::kAll ||
        channelFaps()[c + k] != channelFaps()[c] + static_cast<int>(k))
      return false;
  }
  return true;
}

// Frames [begin, end) of the part's channels masked in on every frame (`mixed` false) or on some
// (`mixed` true: `held` carries each one's last masked-in output, so those go in frame order).
void readFrames(const JobPart& part, const Strides& s, const float* data, const ClipMasks& masks,
                bool mixed, int begin, int end, std::array<float, gpu::kChannels>& held,
                Clip& out) {
  const ChannelMask kind = mixed ? ChannelMask::kMixed : ChannelMask::kAll;
  for (int block = begin; block < end; block += kBlock) {
    const int blockEnd = std::min(end, block + kBlock);
    for (std::uint32_t l = 0; l < part.channels; ++l) {
      const std::uint32_t c = part.firstChannel + l;
      if (masks[c] != kind) continue;
      const int fap = channelFaps()[c];
      const float* base = data + part.offset + l * s.channel;
      if (!mixed && s.frame == 1 && fourCopiedTogether(part, masks, l)) {
        copyFourColumns(base, s.channel, block, blockEnd, fap, out);
        l += 3;
      } else if (mixed) {
        held[l] = holdColumn(base, s.frame, block, blockEnd, fap, held[l], out);
      } else {
        copyColumn(base, s.frame, block, blockEnd, fap, out);
      }
    }
  }
}

// The fully masked channels' copies, split by frames over `workers` threads.
void copyFrames(const JobPart& part, const Strides& s, const float* data, const ClipMasks& masks,
                unsigned workers, Clip& out) {
  std::vector<std::exception_ptr> errors(workers);
  const auto run = [&](unsigned t) {
    const int blocks = (out.frames + kBlock - 1) / kBlock;
    const int begin = static_cast<int>(std::int64_t{blocks} * t / workers) * kBlock;
    const int end =
        std::min(out.frames, static_cast<int>(std::int64_t{blocks} * (t + 1) / workers) * kBlock);
    std::array<float, gpu::kChannels> unused{};
    try {
      readFrames(part, s, data, masks, false, begin, end, unused, out);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  {
    std::vector<std::jthread> threads;
    for (unsigned t = 1; t < workers; ++t) threads.emplace_back(run, t);
    run(0);
  }  // joined
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace

void readPart(const JobPart& part, DataLayout layout, std::span<const float> outputs,
              const ClipMasks& masks, Clip& out, unsigned threads) {
  const Strides s = stridesOf(layout, static_cast<std::uint64_t>(out.frames), part.channels);
  const unsigned workers = out.frames >= kParallelUnpackFrames ? std::max(threads, 1u) : 1u;
  copyFrames(part, s, outputs.data(), masks, workers, out);
  // A channel never masked in is 0 in the input and stays 0: `out` already has it.
  std::array<float, gpu::kChannels> held{};
  readFrames(part, s, outputs.data(), masks, true, 0, out.frames, held, out);
}

}  // namespace facemote::vk
