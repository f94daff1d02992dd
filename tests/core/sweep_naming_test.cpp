// `facemote sweep` output names: unique per parameter set and per clip, readable, the same on
// every run; and clip arguments expanded from directories.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "core_cpu/error.h"
#include "core_cpu/sweep_plan.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

namespace fs = std::filesystem;

TEST(SweepNaming, TwoDecimalsWhenTheyKeepValuesApart) {
  const std::vector<Effort> sets{{0.5f, 1, 0, -0.25f}, {-1, 0, 0, 0}};
  const ParameterNamer namer(sets);
  EXPECT_EQ(namer.name(sets[0]), "s+0.50_w+1.00_t+0.00_f-0.25");
  EXPECT_EQ(namer.name(sets[1]), "s-1.00_w+0.00_t+0.00_f+0.00");
  EXPECT_EQ(namer.name(Effort{-0.0f, 0, 0, 0}), "s+0.00_w+0.00_t+0.00_f+0.00");
}

TEST(SweepNaming, MoreDecimalsOnlyForTheParameterThatNeedsThem) {
  const std::vector<Effort> sets =
      cartesianProduct({parseValueList("0:0.01:11", "--space"), {0}, {0.5f}, {0}});
  const ParameterNamer namer(sets);
  std::set<std::string> names;
  for (const Effort& e : sets) names.insert(namer.name(e));
  EXPECT_EQ(names.size(), sets.size());
  EXPECT_EQ(namer.name(sets[1]), "s+0.001_w+0.00_t+0.50_f+0.00");
}

TEST(SweepNaming, EveryNameOfALargeProductIsDistinct) {
  const std::vector<float> axis = parseValueList("-1:1:7", "--space");
  const std::vector<Effort> sets = cartesianProduct({axis, axis, axis, axis});
  const ParameterNamer namer(sets);
  std::set<std::string> names;
  for (const Effort& e : sets) names.insert(namer.name(e));
  EXPECT_EQ(names.size(), sets.size());
  EXPECT_EQ(namer.name(sets[1]), "s-1.00_w-1.00_t-1.00_f-0.67");
}

TEST(SweepNaming, ValuesTooCloseToNameAreRefused) {
  const std::vector<Effort> sets{{0, 0, 0, 0}, {0, 0, 0, 1e-7f}};
  EXPECT_THROW(ParameterNamer{sets}, InputError);
}

TEST(SweepNaming, ClipDirectoriesAreStemsDisambiguatedWhenShared) {
  const std::vector<std::string> paths{
      "a/beg.fap", "b/beg.fap", "joy.fap", "c/beg~1.fap", "x/manifest.jsonl.fap", "..fap"};
  EXPECT_EQ(clipDirectoryNames(paths),
            (std::vector<std::string>{"beg~2", "beg~3", "joy", "beg~1", "clip~1", "clip~2"}));
  EXPECT_EQ(clipDirectoryNames(std::vector<std::string>{"d/anger.fap"}),
            (std::vector<std::string>{"anger"}));
}

TEST(SweepNaming, DirectoryArgumentGivesItsFapFilesSorted) {
  const std::string xface = test::sharedDataDir() + "/xface";
  const std::vector<std::string> files = expandClipArguments(std::vector<std::string>{xface});
  ASSERT_EQ(files.size(), 6u);
  EXPECT_EQ(fs::path(files.front()).filename(), "anger.fap");
  EXPECT_EQ(fs::path(files.back()).filename(), "joy.fap");
  EXPECT_TRUE(std::is_sorted(files.begin(), files.end()));
}

TEST(SweepNaming, DirectoryScanIsNotRecursiveAndSkipsOtherFiles) {
  const fs::path dir = test::tempDir();
  fs::create_directory(dir / "sub");
  std::ofstream(dir / "sub" / "deep.fap") << "x";
  std::ofstream(dir / "b.fap") << "x";
  std::ofstream(dir / "a.fap") << "x";
  std::ofstream(dir / "notes.txt") << "x";
  fs::create_directory(dir / "dir.fap");
  const std::vector<std::string> files =
      expandClipArguments(std::vector<std::string>{dir.string()});
  EXPECT_EQ(files, (std::vector<std::string>{(dir / "a.fap").string(), (dir / "b.fap").string()}));
}

TEST(SweepNaming, BadClipArgumentsAreRefused) {
  const fs::path dir = test::tempDir();
  EXPECT_THROW(expandClipArguments(std::vector<std::string>{dir.string()}), InputError);
  EXPECT_THROW(expandClipArguments(std::vector<std::string>{(dir / "missing.fap").string()}),
               InputError);
  std::ofstream(dir / "a.fap") << "x";
  const std::vector<std::string> twice{dir.string(), (dir / "." / "a.fap").string()};
  EXPECT_THROW(expandClipArguments(twice), InputError);
}

}  // namespace
}  // namespace facemote
