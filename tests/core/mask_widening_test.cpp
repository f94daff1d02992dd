// Widened output masks (core_cpu/mask_widening.h): read back by an emulation of each player's rule
// for masked-out values (MPEG-4 holds the last masked-in value, Xface shows 0), the default output
// looks the same in both and shows the whole modified movement; `--masks keep` does not (the
// artefact the widening removes), and neutral stays the exact identity.
#include "core_cpu/mask_widening.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "core_cpu/error.h"
#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

// What a holding player (MPEG-4) shows of `fap`, as written integers.
std::vector<double> writtenHoldingReading(const Clip& clip, int fap) {
  std::vector<double> shown(clip.frames);
  double held = 0;
  for (int f = 0; f < clip.frames; ++f) {
    if (clip.masked(f, fap)) held = std::round(clip.value(f, fap));
    shown[f] = held;
  }
  return shown;
}

// What a zero-when-masked-out player (Xface) shows.
std::vector<double> zeroReading(const Clip& clip, int fap) {
  std::vector<double> shown(clip.frames);
  for (int f = 0; f < clip.frames; ++f)
    shown[f] = clip.masked(f, fap) ? std::round(clip.value(f, fap)) : 0.0;
  return shown;
}

std::vector<int> affectedFaps() {
  std::vector<int> faps;
  for (const FapInfo& info : fapTable())
    if (info.affected) faps.push_back(info.number);
  return faps;
}

Clip runOne(Backend& backend, const Clip& clip, const Effort& effort) {
  Clip result;
  const std::vector<Job> jobs{{0, effort}};
  backend.run(std::span(&clip, 1), jobs, test::defaultModel(),
              [&](std::size_t, const Clip& out) { result = out; });
  return result;
}

const std::vector<Effort>& spreadingEfforts() {
  static const std::vector<Effort> efforts{
      presetByName("indirect-sustained"), presetByName("free"), {0, 0, -0.4f, -0.6f}};
  return efforts;
}

TEST(MaskWidening, BothPlayersShowTheWholeModifiedMovement) {
  WidenedMasksBackend widened(std::make_unique<CpuBackend>());
  for (const Clip& input : test::realClipData()) {
    for (const Effort& effort : spreadingEfforts()) {
      const Clip out = runOne(widened, input, effort);
      const Clip computed = modifyClip(maskEveryAffectedFrame(input), effort, test::defaultModel());
      for (int fap : affectedFaps()) {
        if (writtenHoldingReading(input, fap) != zeroReading(input, fap))
          continue;  // input ambiguous
        const std::vector<double> held = writtenHoldingReading(out, fap);
        ASSERT_EQ(held, zeroReading(out, fap)) << input.name << ", " << fapInfo(fap).name;
        for (int f = 0; f < input.frames; ++f) {
          ASSERT_EQ(held[f], std::round(computed.value(f, fap)))
              << input.name << ", " << fapInfo(fap).name << ", frame " << f;
          if (input.masked(f, fap)) {
            ASSERT_TRUE(out.masked(f, fap));
          }
        }
      }
    }
  }
}

TEST(MaskWidening, KeepingTheMasksLeavesTheBlinkHeldOpenInAHoldingPlayer) {
  const Clip& beg = test::realClipData()[1];
  CpuBackend keep;
  const Clip out = runOne(keep, beg, presetByName("indirect-sustained"));
  const std::vector<double> held = writtenHoldingReading(out, test::kCloseTLEyelid);
  EXPECT_NE(held, zeroReading(out, test::kCloseTLEyelid));
  EXPECT_GT(held.back(), 100);  // the smoothed blink's last written value, kept to the end
  WidenedMasksBackend widened(std::make_unique<CpuBackend>());
  const Clip fixed = runOne(widened, beg, presetByName("indirect-sustained"));
  EXPECT_EQ(writtenHoldingReading(fixed, test::kCloseTLEyelid).back(), 0);
  int masked = 0;
  for (int f = 0; f < beg.frames; ++f) masked += fixed.masked(f, test::kCloseTLEyelid);
  EXPECT_LT(masked, beg.frames) << "the mask should return to the input's once the blink ends";
}

TEST(MaskWidening, NeutralAndUnchangedOutputsKeepTheInputExactly) {
  WidenedMasksBackend widened(std::make_unique<CpuBackend>());
  for (const Clip& input : test::realClipData()) {
    const Clip out = runOne(widened, input, {});
    EXPECT_EQ(out.mask, input.mask) << input.name;
    EXPECT_EQ(out.values, input.values) << input.name;
  }
}

// Every affected FAP masked in on every frame; every other bit and every value as in the input.
TEST(MaskWidening, MaskingEveryAffectedFrameSetsTheAffectedBitsAlone) {
  Clip input = test::realClipData().front();
  for (int f = 0; f < input.frames; ++f) {
    for (int fap = 1; fap <= kFapCount; ++fap) input.setMasked(f, fap, (f + fap) % 5 == 0);
  }
  const Clip all = maskEveryAffectedFrame(input);
  EXPECT_EQ(all.values, input.values);
  for (int f = 0; f < input.frames; ++f) {
    for (const FapInfo& info : fapTable()) {
      ASSERT_EQ(all.masked(f, info.number), info.affected || input.masked(f, info.number))
          << "frame " << f << ", FAP " << info.number;
    }
  }
}

// A backend with run() alone: Backend::runUnheld's default (copies masked in everywhere).
class RunOnly final : public Backend {
 public:
  std::string name() const override { return "run-only"; }
  void run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
           const JobSink& sink) override {
    CpuBackend().run(clips, jobs, model, sink);
  }
};

// runUnheld gives the values run() gives on the clips with every affected frame masked in, bit
// for bit: the CPU reference on one thread and on three, and the default. The synthesized clips
// mask out the FAPs they never animate and, in some, the eyelids between blinks, so run() on them
// holds values; the CPU reference leaves each output its input's masks.
TEST(MaskWidening, RunUnheldIsARunOnEveryAffectedFrameMaskedIn) {
  std::vector<Clip> clips, everyFrame;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    clips.push_back(synthesizeClip({.seed = seed, .frames = 200, .symmetric = seed % 2 == 0}));
    everyFrame.push_back(maskEveryAffectedFrame(clips.back()));
  }
  std::vector<Job> jobs;
  for (std::uint32_t c = 0; c < clips.size(); ++c) {
    for (const Effort& effort : spreadingEfforts()) jobs.push_back({c, effort});
    jobs.push_back({c, Effort{}});
  }
  const auto outputs = [&](Backend& backend, const std::vector<Clip>& on, bool unheld) {
    std::vector<Clip> out(jobs.size());
    const JobSink sink = [&](std::size_t j, const Clip& clip) { out[j] = clip; };
    if (unheld) {
      backend.runUnheld(on, jobs, test::defaultModel(), sink);
    } else {
      backend.run(on, jobs, test::defaultModel(), sink);
    }
    return out;
  };
  CpuBackend reference;
  const std::vector<Clip> expected = outputs(reference, everyFrame, false);
  const std::vector<Clip> held = outputs(reference, clips, false);
  CpuBackend threads(3);
  RunOnly runOnly;
  for (Backend* backend : std::initializer_list<Backend*>{&reference, &threads, &runOnly}) {
    const std::vector<Clip> unheld = outputs(*backend, clips, true);
    std::size_t holding = 0;
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      EXPECT_EQ(unheld[j].values, expected[j].values) << backend->name() << ", job " << j;
      if (backend != &runOnly) {
        EXPECT_EQ(unheld[j].mask, clips[jobs[j].clip].mask) << backend->name() << ", job " << j;
      }
      holding += held[j].values == expected[j].values ? 0 : 1;
    }
    EXPECT_GT(holding, 0u) << "run() held no value: the clips test nothing";
  }
}

TEST(MaskWidening, ThePolicyIsNamed) {
  EXPECT_EQ(parseMaskPolicy("widen", "--masks"), MaskPolicy::kWiden);
  EXPECT_EQ(parseMaskPolicy("keep", "--masks"), MaskPolicy::kKeep);
  EXPECT_THROW(parseMaskPolicy("wide", "--masks"), InputError);
}

}  // namespace
}  // namespace facemote
