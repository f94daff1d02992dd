// What the Vulkan backend derives from each clip once a run, a word and a vector at a time on
// several threads, is what a plain loop over every frame and FAP gives: each channel's input range
// and whether it is masked in on every frame, on none with every value 0, or otherwise.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "core_cpu/fap_io.h"
#include "core_cpu/synth.h"
#include "host/chunk_io.h"
#include "host/modifier_model.h"
#include "tests/test_data.h"

namespace facemote::vk {
namespace {

ClipRanges plainRanges(const Clip& clip) {
  ClipRanges r;
  for (std::size_t c = 0; c < gpu::kChannels; ++c) {
    const int fap = channelFaps()[c];
    float lo = clip.frames > 0 ? clip.value(0, fap) : 0.0f;
    float hi = lo;
    for (int f = 1; f < clip.frames; ++f) {
      lo = std::min(lo, clip.value(f, fap));
      hi = std::max(hi, clip.value(f, fap));
    }
    r[c] = {0.0f, lo, hi, 0.0f};
  }
  return r;
}

ClipMasks plainMasks(const Clip& clip) {
  ClipMasks masks;
  for (std::size_t c = 0; c < gpu::kChannels; ++c) {
    const int fap = channelFaps()[c];
    int in = 0;
    bool zero = true;
    for (int f = 0; f < clip.frames; ++f) {
      in += clip.masked(f, fap) ? 1 : 0;
      zero = zero && clip.value(f, fap) == 0.0f;
    }
    masks[c] = in == clip.frames ? ChannelMask::kAll
               : in == 0 && zero ? ChannelMask::kNone
                                 : ChannelMask::kMixed;
  }
  return masks;
}

// Real clips, a synthesized one, an empty one, and one whose channels cover every kind: masked in
// throughout, never with 0 values, never with a held non-zero value, and on some frames.
std::vector<Clip> clipsOfEveryKind() {
  std::vector<Clip> clips;
  for (const std::string& path : test::realClips()) clips.push_back(readFap(path));
  clips.push_back(synthesizeClip({.seed = 3, .frames = 301}));
  clips.emplace_back();
  Clip crafted;
  crafted.resize(70);  // 70 * 68 bits: frames whose masks straddle 64-bit words
  for (std::size_t c = 0; c < gpu::kChannels; ++c) {
    const int fap = channelFaps()[c];
    for (int f = 0; f < crafted.frames; ++f) {
      switch (c % 4) {
        case 0:
          crafted.setMasked(f, fap, true);
          break;
        case 1:
          break;
        case 2:
          crafted.value(f, fap) = 5.0f;
          break;
        default:
          crafted.setMasked(f, fap, (f + static_cast<int>(c)) % 3 == 0);
          break;
      }
      if (c % 4 != 2) crafted.value(f, fap) = static_cast<float>((f * 7 + fap) % 23) - 11.0f;
      if (c % 4 == 1) crafted.value(f, fap) = 0.0f;
    }
  }
  clips.push_back(crafted);
  return clips;
}

bool sameRanges(const ClipRanges& a, const ClipRanges& b) {
  return std::equal(a.begin(), a.end(), b.begin(), [](const auto& x, const auto& y) {
    return x.peak == y.peak && x.xmin == y.xmin && x.xmax == y.xmax && x.pad0 == y.pad0;
  });
}

TEST(ClipStats, RangesAndMasksAreThoseOfAPlainLoopOnAnyThreads) {
  const std::vector<Clip> clips = clipsOfEveryKind();
  for (const unsigned threads : {1u, 3u}) {
    const std::vector<ClipRanges> ranges = inputRanges(clips, threads);
    const std::vector<ClipMasks> masks = channelMasks(clips, threads);
    ASSERT_EQ(ranges.size(), clips.size());
    ASSERT_EQ(masks.size(), clips.size());
    for (std::size_t i = 0; i < clips.size(); ++i) {
      EXPECT_TRUE(sameRanges(ranges[i], plainRanges(clips[i]))) << "clip " << i;
      EXPECT_EQ(masks[i], plainMasks(clips[i])) << "clip " << i;
    }
  }
  const ClipMasks crafted = channelMasks(clips).back();  // a copy: the vector is a temporary
  EXPECT_EQ(crafted[0], ChannelMask::kAll);              // every kind is met
  EXPECT_EQ(crafted[1], ChannelMask::kNone);
  EXPECT_EQ(crafted[2], ChannelMask::kMixed);
  EXPECT_EQ(crafted[3], ChannelMask::kMixed);
}

}  // namespace
}  // namespace facemote::vk
