// Rows from a sweep directory's manifest: jobs by index or by parameter values, input clips
// first, and every bad pick or malformed line refused with the manifest's line.
#include "preview/sweep_rows.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/core/error_support.h"
#include "tests/test_data.h"

namespace facemote::preview {
namespace {

std::string line(int job, const char* clip, const char* effort, const char* output) {
  return std::string("{\"job\":") + std::to_string(job) + ",\"clip\":\"" + clip + "\"," + effort +
         ",\"output\":\"" + output + "\",\"hash\":\"xxh3-128:0\",\"frames\":107}\n";
}

// A manifest as `facemote sweep` writes one: out of order, two clips, three sets each.
std::string sweepDir() {
  const std::string dir = facemote::test::tempDir();
  std::ofstream out(dir + "/manifest.jsonl");
  const char* neutral = "\"space\":0,\"weight\":0,\"time\":0,\"flow\":0";
  const char* sustained = "\"space\":-1,\"weight\":0,\"time\":-1,\"flow\":0";
  const char* free = "\"space\":0,\"weight\":0,\"time\":0,\"flow\":-1";
  out << line(0, "in/beg.fap", neutral, "beg/n.fap") << line(2, "in/beg.fap", free, "beg/f.fap")
      << line(1, "in/beg.fap", sustained, "beg/s.fap")
      << line(3, "in/joy.fap", neutral, "joy/n.fap")
      << line(4, "in/joy.fap", sustained, "joy/s.fap") << line(5, "in/joy.fap", free, "joy/f.fap");
  return dir;
}

std::vector<std::string> paths(const std::vector<RowSource>& rows) {
  std::vector<std::string> out;
  for (const RowSource& r : rows) out.push_back(r.path);
  return out;
}

TEST(SweepRows, JobsInTheOrderGivenAfterTheirInput) {
  const std::string dir = sweepDir();
  const auto rows = sweepRows(dir, "2,1", std::nullopt);
  EXPECT_EQ(paths(rows),
            (std::vector<std::string>{"in/beg.fap", dir + "/beg/f.fap", dir + "/beg/s.fap"}));
  EXPECT_EQ(rows[0].label, "beg.fap (input)");
  EXPECT_FALSE(rows[0].effort);
  EXPECT_EQ(rows[1].label, "job 2: beg");
  ASSERT_TRUE(rows[2].effort);
  EXPECT_EQ(*rows[2].effort, (Effort{-1, 0, -1, 0}));
}

TEST(SweepRows, WhereMatchesInJobOrderWithEachInputFirst) {
  const std::string dir = sweepDir();
  EXPECT_EQ(paths(sweepRows(dir, std::nullopt, "time=-1")),
            (std::vector<std::string>{"in/beg.fap", "in/joy.fap", dir + "/beg/s.fap",
                                      dir + "/joy/s.fap"}));
  EXPECT_EQ(paths(sweepRows(dir, std::nullopt, "flow=-1,space=0")).size(), 4u);
  EXPECT_EQ(paths(sweepRows(dir, std::nullopt, std::nullopt)).size(), 8u);  // every job
}

TEST(SweepRows, BadPicksAreRefused) {
  const std::string dir = sweepDir();
  auto error = [&](std::optional<std::string> jobs, std::optional<std::string> where) {
    return test::inputErrorOf([&] { sweepRows(dir, jobs, where); });
  };
  EXPECT_NE(
      error("7", std::nullopt).find(dir + "/manifest.jsonl: lists no job 7 (it lists 6 jobs)"),
      std::string::npos);
  EXPECT_NE(error(std::nullopt, "time=0.5").find("no job matches --where time=0.5"),
            std::string::npos);
  EXPECT_NE(error("1", "time=-1").find("give --jobs or --where, not both"), std::string::npos);
  EXPECT_NE(error("1,x", std::nullopt).find("--jobs: expected job numbers like 0,5,9, found 'x'"),
            std::string::npos);
  EXPECT_NE(error("1,1", std::nullopt).find("--jobs: job 1 is given twice"), std::string::npos);
  EXPECT_NE(error(std::nullopt, "speed=1").find("--where: expected PARAMETER=VALUE"),
            std::string::npos);
  EXPECT_NE(error(std::nullopt, "time=2").find("'2' is outside [-1, 1]"), std::string::npos);
  EXPECT_NE(test::inputErrorOf([&] {
              sweepRows(dir + "/nothere", "1", std::nullopt);
            }).find("manifest.jsonl: cannot open"),
            std::string::npos);
}

TEST(SweepRows, MalformedLinesNameTheLine) {
  const std::string dir = facemote::test::tempDir();
  std::ofstream(dir + "/manifest.jsonl")
      << line(0, "a.fap", "\"space\":0,\"weight\":0,\"time\":0,\"flow\":0", "a/0.fap")
      << "{\"job\":1,\"clip\":\"a.fap\",\"output\":\"a/"
         "1.fap\",\"weight\":0,\"time\":0,\"flow\":0}\n"
      << "not json\n";
  EXPECT_NE(test::inputErrorOf([&] {
              sweepRows(dir, "0", std::nullopt);
            }).find("manifest.jsonl:2: space: missing"),
            std::string::npos);
  std::ofstream(dir + "/manifest.jsonl") << "{\"job\":-1}\n";
  EXPECT_NE(test::inputErrorOf([&] {
              sweepRows(dir, "0", std::nullopt);
            }).find("manifest.jsonl:1: job: expected a job number >= 0"),
            std::string::npos);
  std::ofstream(dir + "/manifest.jsonl") << std::string(70000, ' ') << "\n";
  EXPECT_NE(test::inputErrorOf([&] {
              sweepRows(dir, "0", std::nullopt);
            }).find("manifest.jsonl:1: expected a line of at most 64 KiB"),
            std::string::npos);
}

TEST(SweepRows, AtMost32Rows) {
  const std::string dir = facemote::test::tempDir();
  std::ofstream out(dir + "/manifest.jsonl");
  for (int j = 0; j < 40; ++j) {
    out << line(j, "a.fap", "\"space\":0,\"weight\":0,\"time\":0,\"flow\":0", "a/x.fap");
  }
  out.close();
  EXPECT_NE(
      test::inputErrorOf([&] { sweepRows(dir, std::nullopt, "time=0"); }).find("more than 32 rows"),
      std::string::npos);
}

}  // namespace
}  // namespace facemote::preview
