// Space acts on gaze (docs/algorithm.md, "Space and gaze"; docs/tables.md): on the real clips with
// every other upper-face FAP removed, so that gaze is their only upper-face motion, Indirect
// enlarges the eyeball rotations' amplitude by at least 10% and Direct shrinks it by as much,
// Space changes groups 3-4 (eyes, brows) relatively more than group 2 (jaw, lips), the eye pairs
// move together, and Direct narrows the eyes (both lids close a little at rest).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core_cpu/fap_table.h"
#include "core_cpu/modifier.h"
#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

constexpr int kYawL = 23, kYawR = 24, kPitchL = 25, kPitchR = 26;
constexpr int kCloseBLEyelid = 21;

// `clip` with every group 3-4 FAP but the eyeball rotations masked out and 0.
Clip gazeOnly(const Clip& clip) {
  Clip out = clip;
  for (int fap = 19; fap <= 38; ++fap) {
    if (fap >= kYawL && fap <= kPitchR) continue;
    for (int f = 0; f < out.frames; ++f) {
      out.setMasked(f, fap, false);
      out.value(f, fap) = 0;
    }
  }
  return out;
}

// Peak-to-peak of `fap` over the frames it is masked in.
double amplitude(const Clip& clip, int fap) {
  double lo = INFINITY, hi = -INFINITY;
  for (int f = 0; f < clip.frames; ++f) {
    if (!clip.masked(f, fap)) continue;
    lo = std::min(lo, static_cast<double>(clip.value(f, fap)));
    hi = std::max(hi, static_cast<double>(clip.value(f, fap)));
  }
  return hi > lo ? hi - lo : 0;
}

// Sum |out - in| / sum |in| over the masked-in values of the groups' FAPs.
double relativeChange(const Clip& in, const Clip& out, std::initializer_list<int> groups) {
  double change = 0, size = 0;
  for (const FapInfo& info : fapTable()) {
    if (std::find(groups.begin(), groups.end(), info.group) == groups.end()) continue;
    for (int f = 0; f < in.frames; ++f) {
      if (!in.masked(f, info.number)) continue;
      change += std::abs(out.value(f, info.number) - in.value(f, info.number));
      size += std::abs(in.value(f, info.number));
    }
  }
  return size > 0 ? change / size : 0;
}

TEST(SpaceGaze, IndirectLoosensAndDirectFixesTheGaze) {
  for (const Clip& real : test::realClipData()) {
    const Clip clip = gazeOnly(real);
    const Clip indirect = modifyClip(clip, {-1, 0, 0, 0}, test::defaultModel());
    const Clip direct = modifyClip(clip, {1, 0, 0, 0}, test::defaultModel());
    for (int fap : {kYawL, kYawR, kPitchL, kPitchR}) {
      const double a = amplitude(clip, fap);
      ASSERT_GT(a, 100) << real.name << ": no gaze to test on";
      EXPECT_GE(amplitude(indirect, fap), 1.10 * a) << real.name << ", " << fapInfo(fap).name;
      EXPECT_LE(amplitude(direct, fap), 0.90 * a) << real.name << ", " << fapInfo(fap).name;
    }
    for (const Clip* out : {&indirect, &direct}) {
      EXPECT_GT(relativeChange(clip, *out, {3, 4}), relativeChange(clip, *out, {2})) << real.name;
    }
  }
}

TEST(SpaceGaze, EyePairsMoveTogether) {
  for (const Clip& real : test::realClipData()) {
    for (float space : {-1.0f, -0.3f, 0.6f, 1.0f}) {
      const Effort e{space, 0, 0, 0};
      const LinearFunction yaw = modulation(test::defaultModel().tables, kYawL, e);
      const LinearFunction yawR = modulation(test::defaultModel().tables, kYawR, e);
      const LinearFunction pitch = modulation(test::defaultModel().tables, kPitchL, e);
      const LinearFunction pitchR = modulation(test::defaultModel().tables, kPitchR, e);
      EXPECT_EQ(yaw.a, yawR.a);
      EXPECT_EQ(yaw.b, yawR.b);
      EXPECT_EQ(pitch.a, pitchR.a);
      EXPECT_EQ(yaw.a, pitch.a);  // one law for both rotations
    }
    const Clip out = modifyClip(real, {-1, 0, 0, 0}, test::defaultModel());
    for (int f = 0; f < real.frames; ++f) {
      if (real.value(f, kYawL) == real.value(f, kYawR)) {
        ASSERT_EQ(out.value(f, kYawL), out.value(f, kYawR)) << real.name << ", frame " << f;
      }
    }
  }
}

TEST(SpaceGaze, DirectNarrowsTheEyesAndNeutralIsExact) {
  const Model model = test::defaultModel();
  for (int lid : {test::kCloseTLEyelid, kCloseBLEyelid}) {
    const LinearFunction direct = modulation(model.tables, lid, {1, 0, 0, 0});
    EXPECT_GT(direct.b, 0) << fapInfo(lid).name << ": Direct should close the lid at rest";
    const LinearFunction indirect = modulation(model.tables, lid, {-1, 0, 0, 0});
    EXPECT_LE(indirect.b, 0) << fapInfo(lid).name;
    EXPECT_TRUE(modulation(model.tables, lid, {}).identity());
  }
  EXPECT_TRUE(modulation(model.tables, kYawL, {}).identity());
}

}  // namespace
}  // namespace facemote
