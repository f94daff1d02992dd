// resumeRun: what a killed run left is checked against the plan, the finished jobs whose
// outputs still hold their hashes are kept, the manifest is cut back to them, and this shard's
// temporaries and unlisted outputs go, while anything else in the directory stays.
#include <gtest/gtest.h>

#include <filesystem>

#include "core_cpu/resume.h"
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

class ResumeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (std::size_t c = 0; c < run_.clips; ++c)
      fs::create_directories(dir_ / ("c" + std::to_string(c)));
  }
  ResumeState resume(JobRange mine, const std::string& name = "manifest.jsonl") {
    const Directory root = Directory::open(dir_.string());
    return resumeRun(root, name, run_.catalog(mine));
  }
  ToyRun run_;
  fs::path dir_ = test::tempDir();
};

TEST_F(ResumeTest, AFreshDirectoryHasNothingDone) {
  const ResumeState state = resume({0, run_.jobs()});
  EXPECT_EQ(state.kept, 0u);
  EXPECT_EQ(std::count(state.done.begin(), state.done.end(), true), 0);
  EXPECT_FALSE(fs::exists(dir_ / "manifest.jsonl"));
}

TEST_F(ResumeTest, KeepsListedJobsAndCleansWhatAKillLeft) {
  std::string manifest;
  for (std::size_t j : {0, 1, 5}) {
    run_.writeOutput(dir_, j);
    manifest += run_.line(j);
  }
  run_.writeOutput(dir_, 7);  // renamed into place, killed before its line
  writeText(dir_ / "c0/.s2.txt.tmp-123-4", "partial");
  writeText(dir_ / "c2/.s3.txt.tmp-9-0", "partial");
  writeText(dir_ / "c0/notes.txt", "the user's");              // not the run's: stays
  writeText(dir_ / "c1/.s9.txt.tmp-1-1", "not a job's name");  // no job s9: stays
  writeText(dir_ / "manifest.jsonl", manifest + run_.line(6).substr(0, 10));  // a cut last line
  const ResumeState state = resume({0, run_.jobs()});
  EXPECT_EQ(state.kept, 3u);
  EXPECT_TRUE(state.droppedTail);
  EXPECT_EQ(state.removed, 3u);
  EXPECT_TRUE(state.done[0] && state.done[1] && state.done[5] && !state.done[6] && !state.done[7]);
  EXPECT_EQ(readText(dir_ / "manifest.jsonl"), manifest);
  EXPECT_FALSE(fs::exists(dir_ / run_.output(7)));
  EXPECT_FALSE(fs::exists(dir_ / "c0/.s2.txt.tmp-123-4"));
  EXPECT_FALSE(fs::exists(dir_ / "c2/.s3.txt.tmp-9-0"));
  EXPECT_TRUE(fs::exists(dir_ / "c0/notes.txt"));
  EXPECT_TRUE(fs::exists(dir_ / "c1/.s9.txt.tmp-1-1"));
  EXPECT_TRUE(fs::exists(dir_ / run_.output(0)));
}

TEST_F(ResumeTest, AListedOutputThatChangedOrWentRunsAgain) {
  for (std::size_t j : {0, 1, 2}) run_.writeOutput(dir_, j);
  writeText(dir_ / "manifest.jsonl", run_.line(0) + run_.line(1) + run_.line(2));
  writeText(dir_ / run_.output(1), "edited");
  fs::remove(dir_ / run_.output(2));
  const ResumeState state = resume({0, run_.jobs()});
  EXPECT_EQ(state.kept, 1u);
  EXPECT_EQ(state.redone, 2u);
  EXPECT_EQ(readText(dir_ / "manifest.jsonl"), run_.line(0));
  EXPECT_FALSE(fs::exists(dir_ / run_.output(1)));  // unlisted now: removed, runs again
}

TEST_F(ResumeTest, AnOutputReachedThroughALinkIsNotTrusted) {
  run_.writeOutput(dir_, 0);
  fs::rename(dir_ / run_.output(0), dir_ / "elsewhere.txt");
  fs::create_symlink(dir_ / "elsewhere.txt", dir_ / run_.output(0));
  writeText(dir_ / "manifest.jsonl", run_.line(0));
  const ResumeState state = resume({0, run_.jobs()});
  EXPECT_FALSE(state.done[0]);
  EXPECT_FALSE(fs::is_symlink(fs::symlink_status(dir_ / run_.output(0))));  // the link went
  EXPECT_TRUE(fs::exists(dir_ / "elsewhere.txt"));                          // not its target
}

TEST_F(ResumeTest, OnlyThisShardsLeftoversGo) {
  run_.writeOutput(dir_, 2);  // shard 0's, unlisted
  run_.writeOutput(dir_, 9);  // shard 1's, being written by it right now
  writeText(dir_ / "c2/.s1.txt.tmp-5-5", "shard 1 writing");
  writeText(dir_ / "manifest.0-of-2.jsonl", "");
  resume({0, 6}, "manifest.0-of-2.jsonl");
  EXPECT_FALSE(fs::exists(dir_ / run_.output(2)));
  EXPECT_TRUE(fs::exists(dir_ / run_.output(9)));
  EXPECT_TRUE(fs::exists(dir_ / "c2/.s1.txt.tmp-5-5"));
}

TEST_F(ResumeTest, AManifestOfAnotherRunIsRefusedNamingTheLine) {
  run_.writeOutput(dir_, 0);
  std::string other = run_.line(0);
  other.replace(other.find("c0/s0.txt"), 9, "c0/s1.txt");
  writeText(dir_ / "manifest.jsonl", run_.line(0) + other);
  const std::string error = inputErrorOf([&] { resume({0, run_.jobs()}); });
  EXPECT_NE(error.find("manifest.jsonl:2: job 0 is listed twice"), std::string::npos) << error;
  writeText(dir_ / "manifest.jsonl", other);
  const std::string changed = inputErrorOf([&] { resume({0, run_.jobs()}); });
  EXPECT_NE(changed.find("manifest.jsonl:1: is not the line this run writes for job 0"),
            std::string::npos)
      << changed;
  EXPECT_EQ(readText(dir_ / "manifest.jsonl"), other);  // a refused resume changes nothing
}

TEST_F(ResumeTest, HostileLinesAreRefusedWithFileAndLine) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"not json\n", ""},
      {"{\"job\":0,\"job\":1}\n", ""},
      {"[1,2]\n", " expected a JSON object with \"job\""},
      {"{\"job\":12,\"output\":\"c0/s0.txt\",\"hash\":\"x\"}\n", " \"job\" must be an integer"},
      {"{\"job\":-1,\"output\":\"a\",\"hash\":\"x\"}\n", " \"job\" must be an integer"},
      {"{\"job\":0,\"output\":\"../../etc/passwd\",\"hash\":\"x\"}\n", " \"output\" must be"},
      {"{\"job\":0,\"output\":\"/etc/passwd\",\"hash\":\"x\"}\n", " \"output\" must be"},
      {"{\"job\":0,\"output\":\"c0/s0.txt\",\"hash\":\"md5:00\"}\n", " \"hash\" must be"},
      {std::string(20000, 'x') + "\n", " line longer than"},
  };
  run_.writeOutput(dir_, 0);
  for (const auto& [text, expected] : cases) {
    writeText(dir_ / "manifest.jsonl", run_.line(0) + text);
    const std::string error = inputErrorOf([&] { resume({0, run_.jobs()}); });
    EXPECT_NE(error.find("manifest.jsonl:2:" + expected), std::string::npos)
        << text.substr(0, 60) << " gave: " << error;
  }
}

TEST_F(ResumeTest, AJobOfAnotherShardIsRefused) {
  run_.writeOutput(dir_, 8);
  writeText(dir_ / "manifest.0-of-2.jsonl", run_.line(8));
  const std::string error = inputErrorOf([&] { resume({0, 6}, "manifest.0-of-2.jsonl"); });
  EXPECT_NE(error.find(":1: job 8 is not one of this shard's jobs"), std::string::npos) << error;
}

}  // namespace
}  // namespace facemote
