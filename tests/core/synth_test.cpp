// The default-data generator: deterministic, valid FAP files, plausible motion, symmetry as named.
#include "core_cpu/synth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

constexpr int kEyelid = 19;  // close_t_l_eyelid
constexpr int kJaw = 3;      // open_jaw

bool sameClip(const Clip& a, const Clip& b) {
  return a.name == b.name && a.frames == b.frames && a.values == b.values && a.mask == b.mask;
}

// FNV-1a over the clips' names, masks and (integer) values: pins the output bit for bit across
// platforms, independent of how the writer formats it.
uint64_t fingerprint(const std::vector<Clip>& clips) {
  uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&h](uint64_t byte) { h = (h ^ byte) * 0x100000001b3ull; };
  for (const Clip& clip : clips) {
    for (unsigned char ch : clip.name) mix(ch);
    for (int f = 0; f < clip.frames; ++f) {
      for (int fap = 1; fap <= kFapCount; ++fap) mix(clip.masked(f, fap) ? 1 : 0);
    }
    for (float v : clip.values) {
      const auto bits = static_cast<uint32_t>(static_cast<int32_t>(v));
      for (int shift = 0; shift < 32; shift += 8) mix((bits >> shift) & 0xff);
    }
  }
  return h;
}

int maskedFrames(const Clip& clip, int fap) {
  int n = 0;
  for (int f = 0; f < clip.frames; ++f) n += clip.masked(f, fap) ? 1 : 0;
  return n;
}

TEST(Synth, SameSeedSameClipsDifferentSeedDifferent) {
  const std::vector<Clip> a = synthesizeCorpus(4, 7);
  const std::vector<Clip> b = synthesizeCorpus(4, 7);
  const std::vector<Clip> c = synthesizeCorpus(4, 8);
  ASSERT_EQ(a.size(), 4u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(sameClip(a[i], b[i])) << "clip " << i;
    EXPECT_NE(a[i].values, c[i].values) << "clip " << i;
    if (i > 0) {
      EXPECT_NE(a[i].values, a[i - 1].values) << "clips " << i - 1 << " and " << i;
    }
  }
}

// The exact output for seed 1. If the generator is changed on purpose, update the number (and say
// so in the commit); if it changes on another platform, the generator is not portable.
TEST(Synth, OutputIsPinned) {
  const uint64_t actual = fingerprint(synthesizeCorpus(2, 1));
  EXPECT_EQ(actual, 0x9769a67ba6ffe5cbull) << std::hex << "actual 0x" << actual;
}

TEST(Synth, NamesRecordIndexSymmetryAndSeed) {
  const std::vector<Clip> clips = synthesizeCorpus(2, 5, 50);
  EXPECT_EQ(clips[0].name, "synth_000_sym_s5");
  EXPECT_EQ(clips[1].name, "synth_001_asym_s5");
  EXPECT_EQ(clips[0].frames, 50);
  EXPECT_EQ(clips[0].fps, 25.0);
}

TEST(Synth, RejectsEmptyClips) {
  SynthOptions options;
  options.frames = 0;
  EXPECT_THROW(synthesizeClip(options), InputError);
  options.frames = 10;
  for (double fps : {0.0, 0.5, 1001.0, 1e9}) {
    options.fps = fps;
    EXPECT_THROW(synthesizeClip(options), InputError) << fps;
  }
  options.fps = kMaxFps;
  EXPECT_EQ(synthesizeClip(options).fps, kMaxFps);
}

// Values are integers, so the written text reads back exactly: EXPECT_EQ on the float vectors is
// an exact comparison of integers, not of computed floats.
TEST(Synth, FilesRoundTrip) {
  const std::string dir = test::tempDir();
  for (const Clip& clip : synthesizeCorpus(4, 3)) {
    const std::string path = dir + "/" + clip.name + ".fap";
    writeFap(clip, path);
    const Clip back = readFap(path);
    EXPECT_EQ(back.name, clip.name);
    EXPECT_EQ(back.frames, clip.frames);
    EXPECT_NEAR(back.fps, clip.fps, 1e-9);
    EXPECT_EQ(back.mask, clip.mask) << clip.name;
    EXPECT_EQ(back.values, clip.values) << clip.name;
  }
  std::filesystem::remove_all(dir);
}

// Range of masked-in values per unit over the real Xface clips.
std::map<FapUnit, std::pair<float, float>> realRangesByUnit() {
  std::map<FapUnit, std::pair<float, float>> ranges;
  for (const std::string& path : test::realClips()) {
    const Clip clip = readFap(path);
    for (int f = 0; f < clip.frames; ++f) {
      for (int fap = 3; fap <= kFapCount; ++fap) {
        if (!clip.masked(f, fap)) continue;
        const float v = clip.value(f, fap);
        auto [it, fresh] = ranges.try_emplace(fapInfo(fap).unit, v, v);
        it->second = {std::min(it->second.first, v), std::max(it->second.second, v)};
      }
    }
  }
  return ranges;
}

TEST(Synth, ValuesStayInTheRealClipsRangePerUnit) {
  const auto ranges = realRangesByUnit();
  for (const Clip& clip : synthesizeCorpus(8, 1)) {
    for (int fap = 3; fap <= kFapCount; ++fap) {
      for (int f = 0; f < clip.frames; ++f) {
        if (!clip.masked(f, fap)) continue;
        const auto it = ranges.find(fapInfo(fap).unit);
        ASSERT_NE(it, ranges.end())
            << clip.name << " animates " << fapInfo(fap).name << ", whose unit no real clip uses";
        EXPECT_GE(clip.value(f, fap), it->second.first) << clip.name << " " << fapInfo(fap).name;
        EXPECT_LE(clip.value(f, fap), it->second.second) << clip.name << " " << fapInfo(fap).name;
      }
    }
  }
}

TEST(Synth, AnimatesTheFeaturesItPromises) {
  for (const Clip& clip : synthesizeCorpus(8, 1)) {
    for (const char* name : {"open_jaw", "raise_b_midlip", "lower_t_midlip_o", "close_t_l_eyelid",
                             "raise_l_i_eyebrow", "head_pitch", "head_yaw", "head_roll"}) {
      EXPECT_GT(maskedFrames(clip, *fapByName(name)), 0) << clip.name << " " << name;
    }
    EXPECT_EQ(maskedFrames(clip, 1), 0) << "no visemes";
    EXPECT_EQ(maskedFrames(clip, 15), 0) << "shift_jaw is not animated";
  }
}

// Blinks close the eye (peak near 1024 IRISD, as in beg.fap) every 2-5 s; in some clips the
// eyelids are masked in only during blinks, in others always.
TEST(Synth, BlinksCloseTheEyeAndMaskingVaries) {
  int blinkOnly = 0;
  int always = 0;
  for (const Clip& clip : synthesizeCorpus(8, 1)) {
    float peak = 0.0f;
    int closings = 0;
    for (int f = 0; f < clip.frames; ++f) {
      if (!clip.masked(f, kEyelid)) continue;
      peak = std::max(peak, clip.value(f, kEyelid));
      const bool closedNow = clip.value(f, kEyelid) > 512.0f;
      const bool closedBefore = f > 0 && clip.value(f - 1, kEyelid) > 512.0f;
      closings += closedNow && !closedBefore ? 1 : 0;
    }
    EXPECT_GE(peak, 0.9f * 1024.0f) << clip.name;
    EXPECT_LE(peak, 1024.0f) << clip.name;
    EXPECT_GE(closings, 2) << clip.name << ": 10 s should hold at least two blinks";
    EXPECT_LE(closings, 5) << clip.name;
    (maskedFrames(clip, kEyelid) < clip.frames ? blinkOnly : always) += 1;
  }
  EXPECT_GT(blinkOnly, 0);
  EXPECT_GT(always, 0);
}

// Speech-like jaw motion: syllables at 4-5 Hz in bursts with pauses, so the de-meaned jaw crosses
// zero about twice per syllable; allowing for pauses and low syllables, 2-6 "cycles" per second.
TEST(Synth, JawMovesAtSyllableRate) {
  for (const Clip& clip : synthesizeCorpus(8, 1)) {
    double mean = 0.0;
    for (int f = 0; f < clip.frames; ++f) mean += clip.value(f, kJaw);
    mean /= clip.frames;
    int crossings = 0;
    for (int f = 1; f < clip.frames; ++f) {
      crossings += (clip.value(f - 1, kJaw) - mean < 0) != (clip.value(f, kJaw) - mean < 0);
    }
    const double cyclesPerSecond = crossings / 2.0 / (clip.frames / clip.fps);
    EXPECT_GE(cyclesPerSecond, 2.0) << clip.name;
    EXPECT_LE(cyclesPerSecond, 6.0) << clip.name;
  }
}

bool partnersEqual(const Clip& clip) {
  for (const FapInfo& info : fapTable()) {
    for (int f = 0; f < clip.frames; ++f) {
      if (clip.masked(f, info.number) != clip.masked(f, info.mirror)) return false;
      if (clip.value(f, info.number) != clip.value(f, info.mirror)) return false;
    }
  }
  return true;
}

TEST(Synth, SymmetricClipsHaveEqualPartnersOthersDoNot) {
  for (const Clip& clip : synthesizeCorpus(8, 1)) {
    const bool symmetric = clip.name.find("_sym_") != std::string::npos;
    EXPECT_EQ(partnersEqual(clip), symmetric) << clip.name;
  }
}

}  // namespace
}  // namespace facemote
