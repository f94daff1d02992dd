// Vulkan versus the CPU reference (modifyClip): every shared real clip and seeded generated clips,
// over parameter grids that isolate each stage (modulation only, Free, Quick, Sustained), every
// corner of the parameter hypercube and the Table 2 presets, tail sizes up to a 100,000-frame clip,
// with and without a ranges model, in both data layouts, each mapped and staged (the discrete-GPU
// transfers). Tolerances: conformance_support.h,
// justified in docs/conformance.md.
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "core_cpu/batch.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/ranges.h"
#include "core_cpu/synth.h"
#include "host/job_route.h"
#include "host/modifier_model.h"
#include "host/vulkan_backend.h"
#include "tests/test_data.h"
#include "tests/vulkan/conformance_support.h"
#include "tests/vulkan/vk_test_env.h"

namespace facemote::vk::test {
namespace {

struct Variant {
  DataLayout layout;
  bool staging;
};

const std::vector<Clip>& realClipData() {
  static const std::vector<Clip> clips = [] {
    std::vector<Clip> out;
    for (const std::string& path : facemote::test::realClips()) out.push_back(readFap(path));
    return out;
  }();
  return clips;
}

// The real clips and generated ones (symmetric, asymmetric, 30 fps).
std::vector<Clip> sharedAndGenerated() {
  std::vector<Clip> clips = realClipData();
  for (Clip& c : synthesizeCorpus(3, 7, 200)) clips.push_back(std::move(c));
  clips.push_back(synthesizeClip(SynthOptions{.seed = 11, .frames = 180, .fps = 30.0}));
  return clips;
}

// Seeded mixes: each parameter uniform in [lo, hi] of its own range.
std::vector<Effort> randomMixes(int count, unsigned seed, std::array<float, 4> lo,
                                std::array<float, 4> hi) {
  std::mt19937 rng(seed);
  std::vector<Effort> out;
  for (int i = 0; i < count; ++i) {
    std::array<float, 4> v{};
    for (int p = 0; p < 4; ++p) v[p] = std::uniform_real_distribution<float>(lo[p], hi[p])(rng);
    out.push_back({v[0], v[1], v[2], v[3]});
  }
  return out;
}

std::vector<Effort> cat(std::vector<Effort> a, const std::vector<Effort>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

Model rangesModel(double caricature) {
  Model model{defaultTables(), deriveRanges(realClipData())};
  model.ranges->caricature = caricature;
  return model;
}

class VulkanConformanceTest : public VkTest, public ::testing::WithParamInterface<Variant> {
 protected:
  VulkanOptions backendOptions() const {
    VulkanOptions o;
    o.layout = GetParam().layout;
    o.forceStaging = GetParam().staging;
    return o;
  }

  // Runs every clip under every effort on the device and on the reference; fails on any sample
  // outside its tolerance and prints the batch's statistics under `stage`.
  ErrorStats check(const std::string& stage, const std::vector<Clip>& clips,
                   const std::vector<Effort>& efforts, const Model& model) {
    std::vector<Job> jobs;
    for (std::uint32_t c = 0; c < clips.size(); ++c)
      for (const Effort& e : efforts) jobs.push_back({c, e});
    VulkanBackend backend(context(), backendOptions());
    ErrorStats stats;
    std::vector<int> delivered(jobs.size(), 0);
    backend.run(clips, jobs, model, [&](std::size_t j, const Clip& out) {
      ++delivered[j];
      const Clip& in = clips[jobs[j].clip];
      const Clip ref = modifyClip(in, jobs[j].effort, model);
      const Effort& e = jobs[j].effort;
      const std::string name = in.name + " (" + std::to_string(in.frames) + " frames) at (" +
                               std::to_string(e.space) + ", " + std::to_string(e.weight) + ", " +
                               std::to_string(e.time) + ", " + std::to_string(e.flow) + ")";
      stats.add(compareClips(name, in, e, model, ref, out));
    });
    for (std::size_t j = 0; j < jobs.size(); ++j) EXPECT_EQ(delivered[j], 1) << "job " << j;
    EXPECT_EQ(stats.failures, 0u) << stage << ": " << stats.failures
                                  << " samples out of tolerance; first: " << stats.firstFailure
                                  << "\nbatch: " << stats.summary();
    EXPECT_EQ(stats.integerDiffsOver1, 0u);
    std::cout << "[conformance] " << stage << " / " << layoutName(GetParam().layout)
              << (GetParam().staging ? " staged" : "") << ": " << stats.summary() << "\n";
    return stats;
  }
};

const Model& plainModel() {
  static const Model model{defaultTables(), std::nullopt};
  return model;
}

TEST_P(VulkanConformanceTest, ModulationOnly) {
  // Time 0 and flow >= 0: no Free, Quick or Sustained; Bound acts through the tables only.
  std::vector<Effort> grid{{1, 0, 0, 0}, {-1, 0, 0, 0}, {0, 1, 0, 0}, {0, -1, 0, 0}, {0, 0, 0, 1}};
  for (float s : {-1.0f, 1.0f})
    for (float w : {-1.0f, 1.0f})
      for (float f : {0.0f, 1.0f}) grid.push_back({s, w, 0, f});
  grid.push_back(presetByName("direct-strong"));
  grid = cat(grid, randomMixes(8, 1, {-1, -1, 0, 0}, {1, 1, 0, 1}));
  check("modulation", sharedAndGenerated(), grid, plainModel());
}

TEST_P(VulkanConformanceTest, Free) {
  std::vector<Effort> grid{{0, 0, 0, -1}, {0, 0, 0, -0.5f}, {1, -1, 0, -1}, {-1, 1, 0, -1}};
  grid.push_back(presetByName("free"));
  grid = cat(grid, randomMixes(8, 2, {-1, -1, 0, -1}, {1, 1, 0, 0}));
  check("free", sharedAndGenerated(), grid, plainModel());
}

TEST_P(VulkanConformanceTest, Quick) {
  std::vector<Effort> grid{{0, 0, 1, 0}, {0, 0, 0.3f, 0}, {0, 0, 1, 1}, {0, 0, 1, -1}};
  grid = cat(grid, randomMixes(8, 3, {-1, -1, 0, -1}, {1, 1, 1, 1}));
  check("quick", sharedAndGenerated(), grid, plainModel());
}

TEST_P(VulkanConformanceTest, Sustained) {
  std::vector<Effort> grid{{0, 0, -1, 0}, {0, 0, -0.37f, 0}, {0, 0, -1, -1}, {0, 0, -1, 1}};
  grid.push_back(presetByName("indirect-sustained"));
  grid = cat(grid, randomMixes(8, 4, {-1, -1, -1, -1}, {1, 1, 0, 1}));
  check("sustained", sharedAndGenerated(), grid, plainModel());
}

// All 16 corners and the presets, without and with ranges (caricature 1 and 1.5).
TEST_P(VulkanConformanceTest, CornersAndPresetsWithAndWithoutRanges) {
  std::vector<Effort> grid;
  for (int bits = 0; bits < 16; ++bits) {
    const auto v = [&](int p) { return (bits >> p & 1) != 0 ? 1.0f : -1.0f; };
    grid.push_back({v(0), v(1), v(2), v(3)});
  }
  for (const Preset& p : presets()) grid.push_back(p.effort);
  const std::vector<Clip> clips = sharedAndGenerated();
  check("corners", clips, grid, plainModel());
  check("corners+ranges", clips, grid, rangesModel(1.0));
  check("corners+ranges k=1.5", clips, grid, rangesModel(1.5));
}

// 1 frame, the workgroup (64) +- 1, primes.
TEST_P(VulkanConformanceTest, TailSizes) {
  std::vector<Clip> clips;
  for (int frames : {1, 2, 63, 64, 65, 97, 1009})
    clips.push_back(synthesizeClip(SynthOptions{.seed = 100u + frames, .frames = frames}));
  const std::vector<Effort> grid{{1, -1, 0, 1}, {0, 0, 0, -1}, {0, 0, 1, 0},
                                 {0, 0, -1, 0}, {1, 1, 1, -1}, {-1, -1, -1, -1}};
  check("tails", clips, grid, plainModel());
  check("tails+ranges", clips, grid, rangesModel(1.2));
}

TEST_P(VulkanConformanceTest, HundredThousandFrames) {
  const std::vector<Clip> clips{synthesizeClip(SynthOptions{.seed = 5, .frames = 100000})};
  const std::vector<Effort> grid{{1, 1, 0, 0}, {0, 0, 0, -1}, {0, 0, 1, 0}, {0.5f, -1, -1, -1}};
  check("100000 frames", clips, grid, plainModel());
}

// The time threshold's reach picks the path per job: at 25 fps every job takes the narrow fused
// window (reach 8), at 60 fps most take the wide one (reach 24), at 200 fps the threshold of
// most spans more frames than either and those jobs take the separate passes (modulate,
// analyze, free, quick). All three run in the same chunks, and all must match the reference.
TEST_P(VulkanConformanceTest, RadiusBeyondTheFusedWindow) {
  const std::vector<Clip> clips{synthesizeClip(SynthOptions{.seed = 21, .frames = 700, .fps = 200}),
                                synthesizeClip(SynthOptions{.seed = 23, .frames = 400, .fps = 60}),
                                synthesizeClip(SynthOptions{.seed = 22, .frames = 300})};
  const std::vector<Effort> grid{{0, 0, 1, 0}, {0, 0, 0, -1}, {1, -1, 0.5f, -1}, {0, 0, -1, -1}};
  // r = 0.2 fps (1 - time / 2). At 60 fps: 6 for time 1 (narrow), 12, 9 and 18 (wide); at
  // 200 fps: 20 for time 1 (wide), 40, 30 and 60 (the separate passes).
  const std::vector<std::string> at60{"fused", "fused wide", "fused wide", "fused wide"};
  const std::vector<std::string> at200{"fused wide", "separate", "separate", "separate"};
  const Constants& k = plainModel().tables.constants;
  const auto path = [&](const Effort& e, double fps) {
    const std::uint32_t route = describeJob(e, fps, k).route;
    return std::string((route & gpu::kRouteFused) != 0       ? "fused"
                       : (route & gpu::kRouteFusedWide) != 0 ? "fused wide"
                                                             : "separate");
  };
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const Effort& e = grid[i];
    EXPECT_EQ(path(e, clips[0].fps), at200[i]) << "200 fps, time " << e.time;
    EXPECT_EQ(path(e, clips[1].fps), at60[i]) << "60 fps, time " << e.time;
    EXPECT_EQ(path(e, clips[2].fps), "fused") << "25 fps, time " << e.time;
  }
  check("beyond the fused window", clips, grid, plainModel());
}

// fused.comp is specialized per envelope r0 (0 .. kFusedReachWide - 1): clips at 4 to 96 fps
// under Quick, Free and both reach every one of them, each window's shape (r0 0 and 1 have no
// common core), in parts that share chunks with parts of other radii and with plain ones.
TEST_P(VulkanConformanceTest, EveryFusedRadius) {
  std::vector<Clip> clips;
  for (int fps = 4; fps <= 96; fps += 4)
    clips.push_back(synthesizeClip(SynthOptions{.seed = 40u + static_cast<std::uint64_t>(fps),
                                                .frames = 61 + fps,
                                                .fps = static_cast<double>(fps)}));
  const std::vector<Effort> grid{{0, 0, 1, 0},     {0, 0, 0.5f, 0},
                                 {0.3f, 0, 0, -1}, {0, 0.4f, -0.5f, -0.6f},
                                 {0, 0, 0.2f, -1}, {0.5f, -0.5f, 0, 0}};
  const Constants& k = plainModel().tables.constants;
  std::uint32_t radii = 0;
  for (const Clip& c : clips) {
    for (const Effort& e : grid) {
      const gpu::JobDesc d = describeJob(e, c.fps, k);
      if (fusedEnvelope(d)) radii |= 1u << (d.route >> gpu::kRouteRadiusShift);
    }
  }
  EXPECT_EQ(radii, (1u << gpu::kFusedReachWide) - 1) << "r0s reached, as bits";
  check("every fused radius", clips, grid, plainModel());
}

// Above 61 fps Sustained's passes past level 0 spread their taps (docs/algorithm.md, Step T):
// at 120 fps full Sustained reaches level 1, at 1000 fps level 2; the small strengths end in
// level 1's first passes, the fractional one included. Clips at 1000 fps longer than level 2's
// reach (taps 24 frames either side, 72 passes: about 2,300 frames) and shorter.
TEST_P(VulkanConformanceTest, SustainedAtHighRates) {
  const std::vector<Clip> clips{
      synthesizeClip(SynthOptions{.seed = 31, .frames = 400, .fps = 120}),
      synthesizeClip(SynthOptions{.seed = 32, .frames = 700, .fps = 240}),
      synthesizeClip(SynthOptions{.seed = 33, .frames = 3000, .fps = 1000}),
      synthesizeClip(SynthOptions{.seed = 34, .frames = 97, .fps = 1000})};
  const std::vector<Effort> grid{{0, 0, -1, 0},
                                 {0, 0, -0.37f, 0},
                                 {0, 0, -0.004f, 0},
                                 {0, 0, -0.0039f, 0},
                                 {1, -1, -1, -1},
                                 {-1, 1, -0.2f, 1},
                                 presetByName("indirect-sustained")};
  const Constants& k = plainModel().tables.constants;
  EXPECT_GT(describeJob(grid[0], 120, k).spreadWhole, 0u);  // level 1 at 120 fps
  EXPECT_GT(describeJob(grid[0], 1000, k).spreadWhole, 1u * kSustainLevelPasses);  // level 2
  EXPECT_EQ(describeJob(grid[2], 1000, k).spreadWhole, 0u);  // 76.8 passes: level 1's fraction
  EXPECT_GT(describeJob(grid[2], 1000, k).spreadFraction, 0.0f);
  check("sustained at high rates", clips, grid, plainModel());
}

INSTANTIATE_TEST_SUITE_P(Layouts, VulkanConformanceTest,
                         ::testing::Values(Variant{DataLayout::kChannel, false},
                                           Variant{DataLayout::kChannel, true},
                                           Variant{DataLayout::kInterleaved, false},
                                           Variant{DataLayout::kInterleaved, true}),
                         [](const ::testing::TestParamInfo<Variant>& info) {
                           return std::string(layoutName(info.param.layout)) +
                                  (info.param.staging ? "Staged" : "Mapped");
                         });

}  // namespace
}  // namespace facemote::vk::test
