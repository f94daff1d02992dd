// --recursive: a nested corpus becomes clips named by their relative paths, sorted, bounded in
// depth, without entering linked directories or the output directory.
#include <gtest/gtest.h>

#include <filesystem>

#include "core_cpu/corpus.h"
#include "core_cpu/sweep_plan.h"
#include "tests/core/dataset_test_support.h"
#include "tests/core/error_support.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

namespace fs = std::filesystem;
using test::inputErrorOf;

std::vector<std::string> namesOf(const std::vector<CorpusClip>& clips) {
  std::vector<std::string> names;
  for (const CorpusClip& clip : clips) names.push_back(clip.name);
  return names;
}

TEST(Corpus, NestedClipsKeepTheirRelativePaths) {
  const fs::path root = test::tempDir();
  fs::create_directories(root / "actors/b");
  fs::create_directories(root / "actors/a");
  const std::vector<std::string> real = test::realClips();
  fs::copy_file(real[0], root / "actors/b/anger.fap");
  fs::copy_file(real[1], root / "actors/a/beg.fap");
  fs::copy_file(real[2], root / "top.fap");
  test::writeText(root / "actors/readme.txt", "not a clip");
  const std::vector<CorpusClip> clips = expandCorpus(std::vector{root.string()}, "");
  EXPECT_EQ(namesOf(clips), (std::vector<std::string>{"actors/a/beg", "actors/b/anger", "top"}));
  EXPECT_EQ(clips[0].path, (root / "actors/a/beg.fap").string());
}

TEST(Corpus, LinkedDirectoriesAndTheOutputAreNotEntered) {
  const fs::path root = test::tempDir();
  fs::create_directories(root / "in");
  fs::create_directories(root / "out/beg");
  fs::copy_file(test::realClips()[1], root / "in/beg.fap");
  fs::copy_file(test::realClips()[1], root / "out/beg/s+0.00_w+0.00_t+0.00_f+0.00.fap");
  fs::create_directory_symlink(test::sharedDataDir(), root / "in/shared");
  fs::create_directories(root / "earlier/joy");  // an earlier run's directory
  test::writeText(root / "earlier/run.json", "{}");
  fs::copy_file(test::realClips()[5], root / "earlier/joy/s+0.00_w+0.00_t+0.00_f+0.00.fap");
  const std::vector<CorpusClip> clips =
      expandCorpus(std::vector{root.string()}, (root / "out").string());
  EXPECT_EQ(namesOf(clips), std::vector<std::string>{"in/beg"});
}

TEST(Corpus, DepthIsBounded) {
  const fs::path root = test::tempDir();
  fs::path deep = root;
  for (std::size_t d = 0; d <= kMaxCorpusDepth; ++d) deep /= "d";
  fs::create_directories(deep);
  fs::copy_file(test::realClips()[0], deep / "x.fap");
  EXPECT_NE(inputErrorOf([&] {
              expandCorpus(std::vector{root.string()}, "");
            }).find("is nested deeper than 32 directories"),
            std::string::npos);
}

TEST(Corpus, EmptyTreesAndRepeatsAreRefused) {
  const fs::path root = test::tempDir();
  fs::create_directories(root / "a/b");
  EXPECT_NE(inputErrorOf([&] {
              expandCorpus(std::vector{root.string()}, "");
            }).find("contains no .fap files at any depth"),
            std::string::npos);
  fs::copy_file(test::realClips()[0], root / "a/b/x.fap");
  EXPECT_NE(inputErrorOf([&] {
              expandCorpus(std::vector{root.string(), (root / "a/b/x.fap").string()}, "");
            }).find("is the same file as"),
            std::string::npos);
}

TEST(Corpus, NestedNamesAreDisambiguatedAndNeverTheRunsOwnFiles) {
  EXPECT_EQ(uniqueClipNames({"a/beg", "a/beg", "run.json", "manifest.0-of-2.jsonl/x", "b"}),
            (std::vector<std::string>{"a/beg~1", "a/beg~2", "clip~1", "clip~2", "b"}));
}

}  // namespace
}  // namespace facemote
