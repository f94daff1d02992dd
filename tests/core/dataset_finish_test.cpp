// The run's files in its directory: run.json compared field by field, shards' manifests
// counted, and `dataset finish` that marks a directory complete only when every job is listed
// once with its hash holding, merging the shards' manifests.
#include <gtest/gtest.h>

#include <filesystem>

#include "core_cpu/dataset_dir.h"
#include "core_cpu/dataset_finish.h"
#include "core_cpu/run_identity.h"
#include "tests/core/dataset_test_support.h"
#include "tests/core/error_support.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

namespace fs = std::filesystem;
using test::inputErrorOf;
using test::readText;
using test::ToyRun;
using test::writeText;

RunIdentity identityOf(std::size_t jobs, const std::string& backend) {
  return RunIdentity{{"command", "sweep"}, {"jobs", jobs}, {"backend", backend}};
}

TEST(RunIdentity, RecordedOnceThenCompared) {
  const fs::path dir = test::tempDir();
  const Directory root = Directory::open(dir.string());
  recordRunIdentity(root, identityOf(12, "cpu"));
  recordRunIdentity(root, identityOf(12, "cpu"));  // a second shard, or a resume
  EXPECT_EQ(readRunIdentity(root)->at("jobs"), 12);
  const std::string error =
      inputErrorOf([&] { recordRunIdentity(root, identityOf(10, "vulkan")); });
  EXPECT_NE(error.find("run.json: records a different run than this command: jobs: 12 there, 10 "
                       "now; backend: \"cpu\" there, \"vulkan\" now"),
            std::string::npos)
      << error;
}

TEST(RunIdentity, AHostileRunFileIsRefused) {
  const fs::path dir = test::tempDir();
  const Directory root = Directory::open(dir.string());
  for (const char* text : {"[]", "{\"jobs\":-1}", "{\"jobs\":1e300}", "{\"x\":1}", "{"}) {
    writeText(dir / "run.json", text);
    EXPECT_NE(inputErrorOf([&] { readRunIdentity(root); }).find("run.json"), std::string::npos)
        << text;
  }
  fs::remove(dir / "run.json");
  fs::create_symlink("/etc/hostname", dir / "run.json");
  EXPECT_NE(inputErrorOf([&] { readRunIdentity(root); }).find("symbolic link"), std::string::npos);
}

TEST(DatasetDir, ShardManifestsNameTheirSplit) {
  EXPECT_EQ(manifestName({0, 1}), "manifest.jsonl");
  EXPECT_EQ(manifestName({2, 4}), "manifest.2-of-4.jsonl");
  const fs::path dir = test::tempDir();
  const Directory root = Directory::open(dir.string());
  EXPECT_FALSE(shardCountIn(root));
  for (const char* name : {"manifest.jsonl", "manifest.4-of-4.jsonl", "manifest.01-of-4.jsonl",
                           "manifest.1-of-4.json", "xmanifest.1-of-4.jsonl"}) {
    writeText(dir / name, "");
  }
  EXPECT_FALSE(shardCountIn(root));
  writeText(dir / "manifest.1-of-4.jsonl", "");
  EXPECT_EQ(shardCountIn(root), 4u);
  writeText(dir / "manifest.0-of-3.jsonl", "");
  EXPECT_NE(inputErrorOf([&] { shardCountIn(root); }).find("two splits"), std::string::npos);
}

class FinishTest : public ::testing::Test {
 protected:
  // Runs the toy run as `shards` shards would, each listing its jobs in its own manifest.
  void runSharded(std::size_t shards) {
    recordRunIdentity(Directory::open(dir_.string()), identityOf(run_.jobs(), "cpu"));
    for (std::size_t k = 0; k < shards; ++k) {
      const std::vector<JobGroup> groups(run_.clips, JobGroup{run_.sets, 100});
      const JobRange range = shardRange({k, shards}, groups);
      std::string lines;
      for (std::size_t j = range.begin; j < range.end; ++j) {
        run_.writeOutput(dir_, j);
        lines += run_.line(j);
      }
      writeText(dir_ / manifestName({k, shards}), lines);
    }
  }
  std::string finishError() {
    return inputErrorOf([&] { finishDataset(dir_.string()); });
  }
  ToyRun run_;
  fs::path dir_ = test::tempDir();
};

TEST_F(FinishTest, MergesTheShardsAndMarksTheDirectoryComplete) {
  runSharded(3);
  const FinishResult result = finishDataset(dir_.string());
  EXPECT_EQ(result.jobs, run_.jobs());
  EXPECT_EQ(result.shards, 3u);
  std::string all;
  for (std::size_t j = 0; j < run_.jobs(); ++j) all += run_.line(j);  // shard order = job order
  EXPECT_EQ(readText(dir_ / "manifest.jsonl"), all);
  EXPECT_TRUE(fs::exists(dir_ / "complete.json"));
  EXPECT_FALSE(fs::exists(dir_ / "manifest.0-of-3.jsonl"));
  EXPECT_EQ(finishDataset(dir_.string()).jobs, run_.jobs());  // again: checks, changes nothing
  EXPECT_EQ(readText(dir_ / "manifest.jsonl"), all);
}

TEST_F(FinishTest, AMissingShardOrJobIsNotComplete) {
  runSharded(3);
  fs::remove(dir_ / "manifest.1-of-3.jsonl");
  EXPECT_NE(finishError().find("manifest.1-of-3.jsonl: missing: shard 1 of 3 has not started"),
            std::string::npos)
      << finishError();
  writeText(dir_ / "manifest.1-of-3.jsonl", run_.line(4));
  EXPECT_NE(finishError().find("incomplete: 3 of 12 jobs are not listed (the first is job 5)"),
            std::string::npos)
      << finishError();
  EXPECT_FALSE(fs::exists(dir_ / "complete.json"));
  EXPECT_FALSE(fs::exists(dir_ / "manifest.jsonl"));
}

TEST_F(FinishTest, ABrokenHashOrADoubleListingIsNotComplete) {
  runSharded(2);
  writeText(dir_ / run_.output(7), "changed");
  EXPECT_NE(finishError().find("manifest.1-of-2.jsonl:2: "), std::string::npos) << finishError();
  EXPECT_NE(finishError().find("does not hold its hash"), std::string::npos);
  run_.writeOutput(dir_, 7);
  writeText(dir_ / "manifest.1-of-2.jsonl",
            readText(dir_ / "manifest.1-of-2.jsonl") + run_.line(0));
  EXPECT_NE(finishError().find("job 0 is listed twice"), std::string::npos) << finishError();
  EXPECT_FALSE(fs::exists(dir_ / "complete.json"));
}

TEST_F(FinishTest, ADirectoryWithoutARunIsRefused) {
  EXPECT_NE(finishError().find("holds no run.json"), std::string::npos);
}

}  // namespace
}  // namespace facemote
