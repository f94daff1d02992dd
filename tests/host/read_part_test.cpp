// readPart puts a part's outputs where a plain loop would: every frame of a channel masked in on
// every frame, masked-out frames of the others held at the last masked-in output, a channel never
// masked in left as it was; in both layouts, for parts of any channels and frames (four channels
// of consecutive FAPs go as one piece of each row, the rest one by one), on one thread or more.
// A non-finite output is named by the frame and FAP that a loop over blocks of 256 frames, channel
// by channel in each, meets first (as the copy a column at a time did).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core_cpu/error.h"
#include "core_cpu/synth.h"
#include "host/chunk_io.h"
#include "host/modifier_model.h"

namespace facemote::vk {
namespace {

struct Part {
  std::uint32_t firstChannel;
  std::uint32_t channels;
};

std::uint64_t channelStride(DataLayout layout, int frames) {
  return layout == DataLayout::kInterleaved ? 1 : paddedFrames(static_cast<std::uint64_t>(frames));
}
std::uint64_t frameStride(DataLayout layout, std::uint32_t channels) {
  return layout == DataLayout::kInterleaved ? channels : 1;
}

// What readPart should make of `outputs` for `part` of `input`.
Clip plainRead(const Clip& input, const Part& part, DataLayout layout,
               const std::vector<float>& outputs, const ClipMasks& masks) {
  Clip out = input;
  const std::uint64_t cs = channelStride(layout, input.frames);
  const std::uint64_t fs = frameStride(layout, part.channels);
  for (std::uint32_t l = 0; l < part.channels; ++l) {
    const std::uint32_t c = part.firstChannel + l;
    const int fap = channelFaps()[c];
    float held = 0.0f;
    for (int f = 0; f < input.frames; ++f) {
      const float v = outputs[l * cs + static_cast<std::uint64_t>(f) * fs];
      if (masks[c] == ChannelMask::kAll) out.value(f, fap) = v;
      if (masks[c] == ChannelMask::kMixed) {
        if (input.masked(f, fap)) held = v;
        out.value(f, fap) = held;
      }
    }
  }
  return out;
}

// A synthesized clip with every affected channel masked in, except a few: some masked in on part
// of the frames, some never (at 0), so groups of four meet every kind.
Clip clipOfEveryKind(int frames) {
  Clip clip = synthesizeClip({.seed = 9, .frames = frames});
  for (std::size_t c = 0; c < gpu::kChannels; ++c) {
    const int fap = channelFaps()[c];
    for (int f = 0; f < frames; ++f) {
      const bool in = c % 11 == 5 ? (f % 3 != 0) : c % 11 != 9;
      clip.setMasked(f, fap, in);
      if (c % 11 == 9) clip.value(f, fap) = 0.0f;
    }
  }
  return clip;
}

std::vector<float> outputsFor(const Clip& clip, const Part& part) {
  std::vector<float> outputs(paddedFrames(static_cast<std::uint64_t>(clip.frames)) * part.channels);
  for (std::size_t i = 0; i < outputs.size(); ++i)
    outputs[i] = static_cast<float>((i * 37) % 2001) - 1000.5f;
  return outputs;
}

const std::vector<Part> kParts{{0, gpu::kChannels}, {0, 5}, {1, 10}, {22, 8}, {23, 28}, {47, 4}};

TEST(ReadPart, PutsEveryOutputWhereAPlainLoopWould) {
  for (const int frames : {1, 3, 7, 258, 20001}) {
    const Clip input = clipOfEveryKind(frames);
    const ClipMasks masks = channelMasks(std::vector<Clip>{input})[0];
    for (const DataLayout layout : {DataLayout::kChannel, DataLayout::kInterleaved}) {
      for (const Part& p : kParts) {
        const std::vector<float> outputs = outputsFor(input, p);
        const Clip expected = plainRead(input, p, layout, outputs, masks);
        for (const unsigned threads : {1u, 3u}) {
          Clip out = input;
          const JobPart part{
              .job = 0, .input = 0, .firstChannel = p.firstChannel, .channels = p.channels};
          readPart(part, layout, outputs, masks, out, threads);
          ASSERT_EQ(out.values, expected.values)
              << frames << " frames, channels " << p.firstChannel << "+" << p.channels << ", "
              << (layout == DataLayout::kChannel ? "channel" : "interleaved") << ", " << threads
              << " threads";
        }
      }
    }
  }
}

TEST(ReadPart, NamesTheNonFiniteOutputAColumnLoopMeetsFirst) {
  const int frames = 258;  // 64 pieces of four frames and a tail of two
  const Clip input = clipOfEveryKind(frames);
  const ClipMasks masks = channelMasks(std::vector<Clip>{input})[0];
  ASSERT_EQ(masks[1], ChannelMask::kAll);  // channels 0 to 3: one piece of four
  const Part p{0, gpu::kChannels};
  const JobPart part{.job = 0, .input = 0, .firstChannel = 0, .channels = gpu::kChannels};
  // (channel, frame) of two bad values, the one named first: in the same block of frames the
  // lower channel's, whichever frame; else the earlier block's.
  for (const auto& [first, second] : {std::pair{std::pair{2u, 200}, std::pair{3u, 1}},
                                      std::pair{std::pair{1u, 0}, std::pair{0u, 257}},
                                      std::pair{std::pair{1u, 101}, std::pair{30u, 3}},
                                      std::pair{std::pair{2u, 257}, std::pair{3u, 256}}}) {
    std::vector<float> outputs = outputsFor(input, p);
    const std::uint64_t rows = paddedFrames(frames);
    outputs[first.first * rows + first.second] = NAN;
    outputs[second.first * rows + second.second] = -INFINITY;
    Clip out = input;
    try {
      readPart(part, DataLayout::kChannel, outputs, masks, out, 1);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      const int fap = channelFaps()[first.first];
      EXPECT_EQ(std::string(e.what()), "frame " + std::to_string(first.second) + ", " +
                                           std::string(fapInfo(fap).name) +
                                           ": modified value does not fit a float");
    }
  }
}

}  // namespace
}  // namespace facemote::vk
