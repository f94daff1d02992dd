// Shards: --shard K/N and --shard auto read as Slurm and Kubernetes set them, and the job list
// split into parts that are disjoint, cover every job, are the same on every call and carry
// equal samples give or take one job, over the real clips' lengths.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "core_cpu/fap_io.h"
#include "core_cpu/shard.h"
#include "tests/core/error_support.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

using test::inputErrorOf;

EnvLookup envOf(std::map<std::string, std::string> vars) {
  return [vars = std::move(vars)](const char* name) -> const char* {
    const auto found = vars.find(name);
    return found == vars.end() ? nullptr : found->second.c_str();
  };
}
const EnvLookup kNoEnv = envOf({});

TEST(Shard, ExplicitKOfN) {
  EXPECT_EQ(parseShard("2/4", std::nullopt, kNoEnv), (Shard{2, 4}));
  EXPECT_EQ(parseShard("0/1", 1, kNoEnv), (Shard{0, 1}));
  EXPECT_NE(inputErrorOf([] { parseShard("4/4", std::nullopt, kNoEnv); }).find("does not exist"),
            std::string::npos);
  EXPECT_NE(inputErrorOf([] { parseShard("1/0", std::nullopt, kNoEnv); }).find("from 1 to"),
            std::string::npos);
  EXPECT_NE(inputErrorOf([] { parseShard("1/65537", std::nullopt, kNoEnv); }).find("K/N"),
            std::string::npos);
  for (const char* bad : {"", "1", "1/", "/2", "-1/2", "1/2/3", "a/b", "1 /2"}) {
    EXPECT_NE(inputErrorOf([&] { parseShard(bad, std::nullopt, kNoEnv); }).find("expected K/N"),
              std::string::npos)
        << bad;
  }
  EXPECT_NE(inputErrorOf([] { parseShard("1/4", 3, kNoEnv); }).find("--shards 3"),
            std::string::npos);
}

TEST(Shard, AutoReadsASlurmArray) {
  EXPECT_EQ(parseShard("auto", std::nullopt,
                       envOf({{"SLURM_ARRAY_TASK_ID", "3"},
                              {"SLURM_ARRAY_TASK_COUNT", "4"},
                              {"SLURM_ARRAY_TASK_MIN", "0"}})),
            (Shard{3, 4}));
  // --array=1-4: ids 1..4 are shards 0..3, from MIN and MAX when COUNT is absent.
  EXPECT_EQ(parseShard("auto", std::nullopt,
                       envOf({{"SLURM_ARRAY_TASK_ID", "1"},
                              {"SLURM_ARRAY_TASK_MIN", "1"},
                              {"SLURM_ARRAY_TASK_MAX", "4"}})),
            (Shard{0, 4}));
  EXPECT_NE(inputErrorOf([] {
              parseShard("auto", std::nullopt,
                         envOf({{"SLURM_ARRAY_TASK_ID", "2"},
                                {"SLURM_ARRAY_TASK_COUNT", "4"},
                                {"SLURM_ARRAY_TASK_STEP", "2"}}));
            }).find("contiguous"),
            std::string::npos);
  EXPECT_NE(inputErrorOf([] {
              parseShard("auto", std::nullopt, envOf({{"SLURM_ARRAY_TASK_ID", "x1"}}));
            }).find("SLURM_ARRAY_TASK_ID='x1'"),
            std::string::npos);
  EXPECT_NE(inputErrorOf([] {
              parseShard("auto", std::nullopt, envOf({{"SLURM_ARRAY_TASK_ID", "1"}}));
            }).find("SLURM_ARRAY_TASK_COUNT"),
            std::string::npos);
}

TEST(Shard, AutoReadsAKubernetesIndexedJob) {
  EXPECT_EQ(parseShard("auto", 8, envOf({{"JOB_COMPLETION_INDEX", "5"}})), (Shard{5, 8}));
  EXPECT_NE(inputErrorOf([] {
              parseShard("auto", std::nullopt, envOf({{"JOB_COMPLETION_INDEX", "5"}}));
            }).find("needs --shards N"),
            std::string::npos);
  EXPECT_NE(inputErrorOf([] {
              parseShard("auto", 8, envOf({{"JOB_COMPLETION_INDEX", "8"}}));
            }).find("does not exist"),
            std::string::npos);
  EXPECT_NE(inputErrorOf([] { parseShard("auto", std::nullopt, kNoEnv); }).find("neither"),
            std::string::npos);
}

// The six real clips and the crafted dialects (lengths differ), each under `sets` sets.
std::vector<JobGroup> realGroups(std::size_t sets) {
  std::vector<JobGroup> groups;
  for (const std::string& path : test::allSharedFiles()) {
    groups.push_back({sets, static_cast<std::uint64_t>(readFap(path).frames) * 51});
  }
  return groups;
}

void expectPartition(std::span<const JobGroup> groups, std::size_t n) {
  std::uint64_t total = 0, largest = 0;
  std::vector<std::uint64_t> samples;  // per job
  for (const JobGroup& g : groups) {
    for (std::size_t j = 0; j < g.jobs; ++j) samples.push_back(g.samplesPerJob);
    total += g.jobs * g.samplesPerJob;
    largest = std::max(largest, g.samplesPerJob);
  }
  std::size_t next = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const JobRange range = shardRange({k, n}, groups);
    EXPECT_EQ(range.begin, next) << "shard " << k << " of " << n << " leaves a gap or overlaps";
    EXPECT_EQ(shardRange({k, n}, groups).end, range.end) << "not deterministic";
    std::uint64_t own = 0;
    for (std::size_t j = range.begin; j < range.end; ++j) own += samples[j];
    const double share = static_cast<double>(total) / static_cast<double>(n);
    EXPECT_LE(std::abs(static_cast<double>(own) - share), static_cast<double>(largest))
        << "shard " << k << " of " << n << " holds " << own << " samples, the share is " << share;
    next = range.end;
  }
  EXPECT_EQ(next, samples.size()) << "the shards do not cover every job";
}

TEST(Shard, PartsAreDisjointCoveringAndBalancedBySamples) {
  for (std::size_t sets : {1, 3, 10, 97}) {
    const std::vector<JobGroup> groups = realGroups(sets);
    for (std::size_t n : {1, 2, 3, 4, 7, 16, 64, 1000}) expectPartition(groups, n);
  }
}

TEST(Shard, BalancedBySamplesNotJobCount) {
  // One clip ten times as long as the other: two shards split at the samples' midpoint.
  const std::vector<JobGroup> groups{{10, 1000}, {10, 100}};
  const JobRange first = shardRange({0, 2}, groups);
  EXPECT_EQ(first.size(), 6u);  // 5,500 of 11,000 samples: jobs 0..5 hold 6,000 > 5,500 >= 5,000
  expectPartition(groups, 2);
}

TEST(Shard, ZeroSampleJobsAreStillAssigned) {
  const std::vector<JobGroup> groups{{3, 0}, {4, 10}, {2, 0}};
  expectPartition(groups, 3);
  EXPECT_EQ(shardRange({0, 3}, groups).begin, 0u);
  EXPECT_EQ(shardRange({2, 3}, groups).end, 9u);
}

}  // namespace
}  // namespace facemote
