// What a user relies on without looking: neutral is the identity, only affected values change,
// symmetric faces stay symmetric, and the same call gives the same bits. Every comparison here is
// exact on purpose: each property holds by construction (skipped stages, per-channel functions
// shared by partners, no randomness), so a single differing bit is a bug.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core_cpu/error.h"
#include "core_cpu/synth.h"
#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

using test::allClips;
using test::defaultModel;

bool bitEqual(float a, float b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Everything but the affected FAPs' values, compared exactly.
void expectSameExceptAffectedValues(const Clip& in, const Clip& out, const std::string& what) {
  ASSERT_EQ(out.frames, in.frames) << what;
  EXPECT_EQ(out.fps, in.fps) << what;  // copied, not computed
  EXPECT_EQ(out.name, in.name) << what;
  EXPECT_EQ(out.version, in.version) << what;
  EXPECT_EQ(out.mask, in.mask) << what;
  EXPECT_EQ(out.visemes, in.visemes) << what;
  EXPECT_EQ(out.expressions, in.expressions) << what;
  for (const FapInfo& info : fapTable()) {
    if (info.affected) continue;
    for (int f = 0; f < in.frames; ++f) {
      ASSERT_TRUE(bitEqual(out.value(f, info.number), in.value(f, info.number)))
          << what << " " << info.name << " frame " << f;
    }
  }
}

std::vector<Effort> presetAndRandomEfforts() {
  std::vector<Effort> efforts;
  for (const Preset& p : presets()) efforts.push_back(p.effort);
  std::mt19937 rng(20020721);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 6; ++i) efforts.push_back({u(rng), u(rng), u(rng), u(rng)});
  efforts.push_back({-1, -1, -1, -1});
  efforts.push_back({1, 1, 1, 1});
  return efforts;
}

std::string describe(const Clip& clip, const Effort& e) {
  return clip.name + " (" + std::to_string(e.space) + ", " + std::to_string(e.weight) + ", " +
         std::to_string(e.time) + ", " + std::to_string(e.flow) + ")";
}

TEST(ModifierIdentity, NeutralReturnsTheInputBitForBit) {
  const Model model = defaultModel();
  for (const Clip& clip : allClips()) {
    const Clip out = modifyClip(clip, presetByName("neutral"), model);
    expectSameExceptAffectedValues(clip, out, clip.name);
    for (size_t i = 0; i < clip.values.size(); ++i) {
      ASSERT_TRUE(bitEqual(out.values[i], clip.values[i])) << clip.name << " index " << i;
    }
  }
}

TEST(ModifierIdentity, NeutralWithRangesIsStillTheIdentity) {
  Model model = defaultModel();
  const std::vector<Clip> clips = allClips();
  model.ranges = deriveRanges({clips[1]});  // another clip's ranges: some are narrower
  model.ranges->caricature = 1.0;
  const Clip out = modifyClip(clips[0], Effort{}, model);
  EXPECT_EQ(out.values, clips[0].values);
}

TEST(ModifierIdentity, OnlyAffectedValuesChangeForPresetsAndRandomParameters) {
  const Model model = defaultModel();
  for (const Clip& clip : allClips()) {
    for (const Effort& e : presetAndRandomEfforts()) {
      expectSameExceptAffectedValues(clip, modifyClip(clip, e, model), describe(clip, e));
    }
  }
}

TEST(ModifierIdentity, MaskedOutFramesHoldTheLastMaskedInOutput) {
  const Model model = defaultModel();
  for (const Clip& clip : allClips()) {
    const Clip out = modifyClip(clip, {-0.3f, 0.6f, 0.4f, -0.7f}, model);
    Clip held = out;
    holdMaskedOut(held);
    EXPECT_EQ(held.values, out.values) << clip.name;
  }
}

// The reference gathers and writes back channels in groups, in blocks of frames: a hold carries
// across the blocks (gaps from frame 250 to 600 of a 1,000-frame clip span two block edges).
TEST(ModifierIdentity, HoldsCarryAcrossLongClipsGaps) {
  Clip clip = synthesizeClip({.seed = 12, .frames = 1000});
  for (const int fap : {3, 19, 48}) {  // open_jaw, a lid, a head rotation: three groups
    for (int f = 250; f < 600; ++f) clip.setMasked(f, fap, false);
  }
  const Clip out = modifyClip(clip, {-0.3f, 0.6f, 0.4f, -0.7f}, defaultModel());
  Clip held = out;
  holdMaskedOut(held);
  EXPECT_EQ(held.values, out.values);
  EXPECT_EQ(out.value(599, 3), out.value(249, 3));
  EXPECT_NE(out.value(249, 3), 0.0f);
}

// A value the float cannot hold is found channel by channel in FAP order, then frame by frame,
// as one channel at a time would: the lower FAP's frame, though a higher FAP's comes earlier.
TEST(ModifierIdentity, AnOverflowNamesTheFirstChannelInFapOrderThenItsFirstFrame) {
  Clip clip = synthesizeClip({.seed = 13, .frames = 300});
  clip.value(280, 4) = 3.4e38f;  // lower_t_midlip, late
  clip.value(10, 5) = 3.4e38f;   // raise_b_midlip, early
  Clip out;
  try {
    modifyValidatedClip(clip, Effort{0, 1, 0, 0}, defaultModel(), out);  // unvalidated on purpose
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 280, lower_t_midlip: modified value does not fit"),
              std::string::npos)
        << e.what();
  }
}

TEST(ModifierIdentity, SymmetricInputStaysExactlySymmetric) {
  const Model model = defaultModel();
  for (const Clip& source : allClips()) {
    const Clip clip = test::mirroredLeftToRight(source);
    for (const Effort& e : presetAndRandomEfforts()) {
      const Clip out = modifyClip(clip, e, model);
      for (const FapInfo& info : fapTable()) {
        if (info.side != Side::kLeft) continue;
        for (int f = 0; f < clip.frames; ++f) {
          ASSERT_TRUE(bitEqual(out.value(f, info.number), out.value(f, info.mirror)))
              << describe(clip, e) << " " << info.name << " frame " << f;
        }
      }
    }
  }
}

TEST(ModifierIdentity, DeterministicBitForBit) {
  const Model model = defaultModel();
  for (const Clip& clip : allClips()) {
    for (const Effort& e : presetAndRandomEfforts()) {
      EXPECT_EQ(modifyClip(clip, e, model).values, modifyClip(clip, e, model).values)
          << describe(clip, e);
    }
  }
}

TEST(ModifierIdentity, PresetsByName) {
  EXPECT_EQ(presetByName("indirect-sustained"), (Effort{-1, 0, -1, 0}));
  EXPECT_EQ(presetByName("direct-strong"), (Effort{0.5f, 1, 0, 0}));
  EXPECT_EQ(presetByName("free"), (Effort{0, 0, 0, -1}));
  EXPECT_TRUE(presetByName("neutral").neutral());
  EXPECT_THROW(presetByName("angry"), InputError);
}

TEST(ModifierIdentity, BadParametersAreInputErrors) {
  const Model model = defaultModel();
  const Clip& clip = test::realClipData()[0];
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const Effort& bad : {Effort{1.5f, 0, 0, 0}, Effort{0, -1.01f, 0, 0}, Effort{0, 0, nan, 0},
                            Effort{0, 0, 0, std::numeric_limits<float>::infinity()}}) {
    EXPECT_THROW(modifyClip(clip, bad, model), InputError);
  }
  Model withRanges = model;
  withRanges.ranges = deriveRanges({clip});
  withRanges.ranges->caricature = 0.5;
  EXPECT_THROW(modifyClip(clip, Effort{}, withRanges), InputError);
}

}  // namespace
}  // namespace facemote
